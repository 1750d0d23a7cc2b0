<?xml version="1.0"?>
<!-- The mass-spring-damper of diagrams/examples/mass_spring_damper.xml pushed by a force:
     m x'' + c x' + k x = F. Its top-level inport and outports are what an FMU of it takes
     and shows, its parameters the FMU's parameters (blockflow export-fmu, docs/fmi.md). -->
<diagram name="mass_spring_damper" format="1">
  <parameters>
    <parameter name="m" value="1"/>
    <parameter name="c" value="0.4"/>
    <parameter name="k" value="4"/>
    <parameter name="x0" value="1"/>
    <!-- calculated from the others: an FMU shows it, for the master to read, not to set -->
    <parameter name="natural_frequency" value="sqrt(k / m)"/>
  </parameters>
  <simulation stop="10" solver="rk4" step="1e-3"/>
  <inport name="F"/>
  <outport name="x"/>
  <outport name="v"/>
  <block type="Gain" name="push" gain="1/m"/>
  <block type="Integrator" name="velocity" initial="0"/>
  <block type="Integrator" name="position" initial="x0"/>
  <block type="Gain" name="damping" gain="c/m"/>
  <block type="Gain" name="stiffness" gain="k/m"/>
  <block type="Sum" name="acceleration" signs="+--"/>
  <connect from="F" to="push"/>
  <connect from="push" to="acceleration.1"/>
  <connect from="damping" to="acceleration.2"/>
  <connect from="stiffness" to="acceleration.3"/>
  <connect from="acceleration" to="velocity"/>
  <connect from="velocity" to="position"/>
  <connect from="velocity" to="damping"/>
  <connect from="position" to="stiffness"/>
  <connect from="position" to="x"/>
  <connect from="velocity" to="v"/>
</diagram>
