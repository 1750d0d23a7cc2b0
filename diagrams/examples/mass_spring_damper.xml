<?xml version="1.0"?>
<!-- m*x'' + c*x' + k*x = 0 from x(0) = x0, x'(0) = 0: an underdamped oscillator whose
     analytic solution the tests compare against. -->
<diagram name="mass_spring_damper" format="1">
  <parameters>
    <parameter name="m" value="1"/>
    <parameter name="c" value="0.4"/>
    <parameter name="k" value="4"/>
    <parameter name="x0" value="1"/>
  </parameters>
  <simulation stop="10" solver="rk4" step="1e-3"/>
  <block type="Integrator" name="velocity" initial="0"/>
  <block type="Integrator" name="position" initial="x0"/>
  <block type="Gain" name="damping" gain="c/m"/>
  <block type="Gain" name="stiffness" gain="k/m"/>
  <block type="Sum" name="acceleration" signs="--"/>
  <connect from="damping" to="acceleration.1"/>
  <connect from="stiffness" to="acceleration.2"/>
  <connect from="acceleration" to="velocity"/>
  <connect from="velocity" to="position"/>
  <connect from="velocity" to="damping"/>
  <connect from="position" to="stiffness"/>
  <log signal="position" name="x"/>
  <log signal="velocity" name="v"/>
</diagram>
