<?xml version="1.0"?>
<!-- A test: includes cycle_a.xml, which includes this file. -->
<diagram name="cycle_b" format="1">
  <inport name="u"/>
  <subsystem name="a" file="cycle_a.xml"/>
  <connect from="u" to="a.u"/>
</diagram>
