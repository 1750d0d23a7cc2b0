<?xml version="1.0"?>
<!-- A motor driven by a voltage recorded on a test bench, played back from a CSV file.

     data/bench_voltage.csv holds the voltage a data logger took every 0.5 s (a ramp to
     12 V, a hold, a drop to 4 V, with the bench's noise), in the layout blockflow writes
     its own logs: a header `time,voltage`, a row per sample. FromFile plays it back
     interpolated linearly between the samples, as the logger's signal is best known.

     The motor's speed answers the voltage as a first-order lag, K / (tau s + 1), and its
     shaft angle is the speed integrated. Between two samples the voltage is a straight
     line u = u_i + m s (s = t - t_i), so the speed has the closed form
         w(t_i + s) = K (u_i + m (s - tau)) + (w_i - K (u_i - m tau)) e^(-s/tau)
     and the angle its integral; tests/examples_test.cpp reads the CSV itself and sums these
     over the samples. The numbers it must give: w_end, the speed at 10 s (42.32 rad/s),
     and angle_end, the angle at 10 s (658.52 rad).

     Each sample's time is a breakpoint FromFile locates (a kink of the voltage), so dopri5
     steps on every one and integrates each straight piece exactly as far as its
     tolerance goes. -->
<diagram name="measured_voltage" format="1">
  <parameters>
    <parameter name="K" value="10"/>      <!-- speed per volt in steady state [rad/s/V] -->
    <parameter name="tau" value="0.8"/>   <!-- mechanical time constant [s] -->
  </parameters>
  <simulation stop="10" solver="dopri5" rtol="1e-10" atol="1e-10"/>

  <block type="FromFile" name="voltage" file="data/bench_voltage.csv" column="voltage"/>
  <block type="TransferFunction" name="motor" numerator="K" denominator="[tau 1]"/>
  <block type="Integrator" name="shaft"/>

  <connect from="voltage" to="motor"/>
  <connect from="motor" to="shaft"/>

  <log signal="voltage" name="v"/>
  <log signal="motor" name="w"/>
  <log signal="shaft" name="angle"/>

  <metric name="w_end" signal="motor" reduce="final"/>
  <metric name="angle_end" signal="shaft" reduce="final"/>
</diagram>
