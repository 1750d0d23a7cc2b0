<?xml version="1.0"?>
<!-- The fixed-gain baseline of the paper: an incremental PID built only from primitives,
       du(k) = kp (e - e1) + ki e + kd (e - 2 e1 + e2),   u(k) = u(k-1) + du(k),
     around the servo with LuGre friction (paper eqs. 1-4). The experiment's values are in
     docs/paper.md. -->
<diagram name="pid_lugre" format="1">
  <parameters>
    <parameter name="Ts" value="1e-3"/>
    <parameter name="kp" value="2"/>
    <parameter name="ki" value="0.002"/>
    <parameter name="kd" value="300"/>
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

  <!-- incremental PID from delays, sums and gains -->
  <block type="UnitDelay" name="e1" sample_time="Ts"/>
  <block type="UnitDelay" name="e2" sample_time="Ts"/>
  <block type="Sum" name="de" signs="+-"/>
  <block type="Gain" name="two_e1" gain="2"/>
  <block type="Sum" name="dde" signs="+-+"/>
  <block type="Gain" name="P" gain="kp"/>
  <block type="Gain" name="I" gain="ki"/>
  <block type="Gain" name="D" gain="kd"/>
  <block type="Sum" name="du" signs="+++"/>
  <block type="UnitDelay" name="u1" sample_time="Ts"/>
  <block type="Sum" name="u" signs="++"/>
  <connect from="e" to="e1"/>
  <connect from="e1" to="e2"/>
  <connect from="e" to="de.1"/>
  <connect from="e1" to="de.2"/>
  <connect from="e1" to="two_e1"/>
  <connect from="e" to="dde.1"/>
  <connect from="two_e1" to="dde.2"/>
  <connect from="e2" to="dde.3"/>
  <connect from="de" to="P"/>
  <connect from="e" to="I"/>
  <connect from="dde" to="D"/>
  <connect from="P" to="du.1"/>
  <connect from="I" to="du.2"/>
  <connect from="D" to="du.3"/>
  <connect from="u1" to="u.1"/>
  <connect from="du" to="u.2"/>
  <connect from="u" to="u1"/>

  <!-- the servo with LuGre friction, shared with the other paper diagram -->
  <subsystem name="plant" file="servo_lugre.xml"/>
  <connect from="u" to="plant.u"/>

  <!-- what an FMU of this loop shows (blockflow export-fmu, docs/fmi.md); a run ignores them -->
  <outport name="theta"/>
  <outport name="command"/>
  <connect from="plant.theta" to="theta"/>
  <connect from="u" to="command"/>

  <log signal="yd" name="yd" every="Ts"/>
  <log signal="y" name="y" every="Ts"/>
  <log signal="e" name="e" every="Ts"/>
  <log signal="u" name="u" every="Ts"/>

  <!-- the figures of merit of docs/paper.md: t >= 10 s is after the transient -->
  <metric name="max_abs_e" signal="e" reduce="max_abs"/>
  <metric name="ss_max_abs_e" signal="e" reduce="max_abs" from="10"/>
  <metric name="ss_rms_e" signal="e" reduce="rms" from="10"/>
  <metric name="ise" signal="e" reduce="ise"/>
  <metric name="max_abs_u" signal="u" reduce="max_abs"/>

  <figure name="tracking" file="pid_tracking.png" title="Fixed PID: position and error">
    <plot signals="yd, y" ylabel="theta [rad]"/>
    <plot signals="e" ylabel="e [rad]"/>
  </figure>
</diagram>
