<?xml version="1.0"?>
<!-- Two discrete rates (1 ms and 2.5 ms) and a continuous part: a sine sampled at 1 ms,
     delayed at 2.5 ms, and integrated continuously. Every major step is logged. -->
<diagram name="multirate" format="1">
  <parameters>
    <parameter name="T1" value="1e-3"/>
    <parameter name="T2" value="2.5e-3"/>
  </parameters>
  <simulation stop="0.1" solver="rk4" step="1e-3"/>
  <block type="Sine" name="wave" amplitude="1" frequency="5"/>
  <block type="ZeroOrderHold" name="fast" sample_time="T1"/>
  <block type="UnitDelay" name="slow" sample_time="T2" initial="0"/>
  <block type="Gain" name="scaled" gain="2"/>
  <block type="Integrator" name="area" initial="0"/>
  <block type="Clock" name="clock"/>
  <connect from="wave" to="fast"/>
  <connect from="fast" to="slow"/>
  <connect from="slow" to="scaled"/>
  <connect from="fast" to="area"/>
  <log signal="clock" name="t"/>
  <log signal="fast" name="fast"/>
  <log signal="slow" name="slow"/>
  <log signal="scaled" name="scaled"/>
  <log signal="area" name="area"/>
</diagram>
