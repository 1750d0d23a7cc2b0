<?xml version="1.0"?>
<!-- A test: a fault inside a subsystem file (an unknown block type on line 7). -->
<diagram name="bad_inside" format="1">
  <inport name="u"/>
  <outport name="y"/>
  <connect from="u" to="g"/>
  <block type="Gian" name="g"/>
  <connect from="g" to="y"/>
</diagram>
