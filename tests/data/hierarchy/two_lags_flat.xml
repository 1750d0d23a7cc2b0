<?xml version="1.0"?>
<!-- A test: two_lags.xml flattened by hand. -->
<diagram name="two_lags" format="1">
  <simulation stop="2" step="1e-3"/>
  <block type="Step" name="input" time="0.1"/>
  <block type="Gain" name="first_input_gain" gain="1"/>
  <block type="Sum" name="first_error" signs="+-"/>
  <block type="Gain" name="first_speed" gain="1/0.5"/>
  <block type="Integrator" name="first_state"/>
  <block type="Gain" name="second_input_gain" gain="2"/>
  <block type="Sum" name="second_error" signs="+-"/>
  <block type="Gain" name="second_speed" gain="1/0.2"/>
  <block type="Integrator" name="second_state"/>
  <connect from="input" to="first_input_gain"/>
  <connect from="first_input_gain" to="first_error.1"/>
  <connect from="first_state" to="first_error.2"/>
  <connect from="first_error" to="first_speed"/>
  <connect from="first_speed" to="first_state"/>
  <connect from="first_state" to="second_input_gain"/>
  <connect from="second_input_gain" to="second_error.1"/>
  <connect from="second_state" to="second_error.2"/>
  <connect from="second_error" to="second_speed"/>
  <connect from="second_speed" to="second_state"/>
  <log signal="first_state" name="y1"/>
  <log signal="second_state" name="y2"/>
  <log signal="second_error" name="e2"/>
</diagram>
