<?xml version="1.0"?>
<!-- A first-order lag tau*y' = r - y, driven by a step, with a sampled copy of y. -->
<diagram name="first_order" format="1">
  <parameters>
    <parameter name="tau" value="0.5"/>
    <parameter name="Ts" value="0.01"/>
  </parameters>
  <simulation stop="5" solver="rk4" step="1e-3"/>
  <block type="Step" name="input" time="0.1" after="1"/>
  <block type="Sum" name="error" signs="+-"/>
  <block type="Gain" name="rate" gain="1/tau"/>
  <block type="Integrator" name="state" initial="0"/>
  <block type="ZeroOrderHold" name="sampled" sample_time="Ts"/>
  <connect from="input" to="error.1"/>
  <connect from="state" to="error.2"/>
  <connect from="error" to="rate"/>
  <connect from="rate" to="state"/>
  <connect from="state" to="sampled"/>
  <log signal="state" name="y"/>
  <log signal="sampled" name="y_sampled" every="Ts"/>
</diagram>
