<?xml version="1.0"?>
<!-- Figure 1 of the paper: a PID whose gains are tuned online with the Jacobian of an RBF
     network that identifies the servo (paper eqs. 5-23), on the servo with LuGre friction
     (eqs. 1-4). The network's input is X(k) = [du(k-1), y(k-1), y(k-2)]. The experiment's
     values are in docs/paper.md. -->
<diagram name="rbf_pid_lugre" format="1">
  <parameters>
    <parameter name="Ts" value="1e-3"/>
    <parameter name="kp0" value="2"/>
    <parameter name="ki0" value="0.002"/>
    <parameter name="kd0" value="300"/>
    <parameter name="eta_p" value="3e4"/>
    <parameter name="eta_i" value="3"/>
    <parameter name="eta_d" value="1e3"/>
    <parameter name="neurons" value="6"/>
    <parameter name="center0" value="10"/>
    <parameter name="width0" value="20"/>
    <parameter name="weight0" value="1"/>
    <parameter name="eta" value="0.25"/>
    <parameter name="alpha" value="0.5"/>
  </parameters>
  <simulation stop="20" solver="rk4" step="1e-4"/>

  <!-- reference yd(t) = sin(0.5 pi t) and measurement, sampled at Ts -->
  <block type="Sine" name="reference" amplitude="1" frequency="0.25"/>
  <block type="ZeroOrderHold" name="yd" sample_time="Ts"/>
  <block type="ZeroOrderHold" name="y" sample_time="Ts"/>
  <block type="Sum" name="e" signs="+-"/>
  <connect from="reference" to="yd"/>
  <connect from="plant.theta" to="y"/>
  <connect from="yd" to="e.1"/>
  <connect from="y" to="e.2"/>

  <!-- the tuned PID -->
  <block type="PIDTuner" name="pid" sample_time="Ts" kp0="kp0" ki0="ki0" kd0="kd0"
         eta_p="eta_p" eta_i="eta_i" eta_d="eta_d"/>
  <connect from="e" to="pid.e"/>
  <connect from="identifier.jacobian" to="pid.jacobian"/>

  <!-- the identifier, on X(k) = [du(k-1), y(k-1), y(k-2)] and y(k) -->
  <block type="UnitDelay" name="du1" sample_time="Ts"/>
  <block type="UnitDelay" name="y1" sample_time="Ts"/>
  <block type="UnitDelay" name="y2" sample_time="Ts"/>
  <block type="Mux" name="X" inputs="3"/>
  <block type="RBFIdentifier" name="identifier" sample_time="Ts" neurons="neurons"
         center0="center0" width0="width0" weight0="weight0" eta="eta" alpha="alpha"/>
  <connect from="pid.du" to="du1"/>
  <connect from="y" to="y1"/>
  <connect from="y1" to="y2"/>
  <connect from="du1" to="X.1"/>
  <connect from="y1" to="X.2"/>
  <connect from="y2" to="X.3"/>
  <connect from="X" to="identifier.x"/>
  <connect from="y" to="identifier.y"/>

  <!-- the servo with LuGre friction, shared with the other paper diagram -->
  <subsystem name="plant" file="servo_lugre.xml"/>
  <connect from="pid.u" to="plant.u"/>

  <log signal="yd" name="yd" every="Ts"/>
  <log signal="y" name="y" every="Ts"/>
  <log signal="e" name="e" every="Ts"/>
  <log signal="pid.u" name="u" every="Ts"/>
  <log signal="pid.kp" name="kp" every="Ts"/>
  <log signal="pid.ki" name="ki" every="Ts"/>
  <log signal="pid.kd" name="kd" every="Ts"/>
  <log signal="identifier.jacobian" name="jacobian" every="Ts"/>
  <log signal="identifier.ym" name="ym" every="Ts"/>

  <!-- the figures of merit of docs/paper.md: t >= 10 s is after the transient -->
  <metric name="max_abs_e" signal="e" reduce="max_abs"/>
  <metric name="ss_max_abs_e" signal="e" reduce="max_abs" from="10"/>
  <metric name="ss_rms_e" signal="e" reduce="rms" from="10"/>
  <metric name="ise" signal="e" reduce="ise"/>
  <metric name="max_abs_u" signal="pid.u" reduce="max_abs"/>

  <!-- the paper's Figure 3; Figures 4 and 5 compare both controllers (scripts/demo) -->
  <figure name="gains" file="fig3_gains.png" title="Figure 3: PID gains tuned by the RBF network">
    <plot signals="kp" ylabel="kp"/>
    <plot signals="ki" ylabel="ki"/>
    <plot signals="kd" ylabel="kd"/>
  </figure>
  <figure name="tracking" file="rbf_pid_tracking.png" title="RBF-PID: position and error">
    <plot signals="yd, y" ylabel="theta [rad]"/>
    <plot signals="e" ylabel="e [rad]"/>
  </figure>
</diagram>
