<?xml version="1.0"?>
<!-- A test: a subsystem parameter defined by itself. -->
<diagram name="self_dependent" format="1">
  <parameters>
    <parameter name="gain" value="2*gain"/>
  </parameters>
  <inport name="u"/>
  <outport name="y"/>
  <block type="Gain" name="g" gain="gain"/>
  <connect from="u" to="g"/>
  <connect from="g" to="y"/>
</diagram>
