<?xml version="1.0"?>
<!-- A test subsystem: the lag tau*y' = k*u - y. -->
<diagram name="lag" format="1">
  <parameters>
    <parameter name="tau" value="1"/>
    <parameter name="k" value="1"/>
    <parameter name="rate" value="1/tau"/>
  </parameters>
  <inport name="u"/>
  <outport name="y"/>
  <block type="Gain" name="input_gain" gain="k"/>
  <block type="Sum" name="error" signs="+-"/>
  <block type="Gain" name="speed" gain="rate"/>
  <block type="Integrator" name="state"/>
  <connect from="u" to="input_gain"/>
  <connect from="input_gain" to="error.1"/>
  <connect from="state" to="error.2"/>
  <connect from="error" to="speed"/>
  <connect from="speed" to="state"/>
  <connect from="state" to="y"/>
</diagram>
