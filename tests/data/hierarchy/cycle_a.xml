<?xml version="1.0"?>
<!-- A test: includes cycle_b.xml, which includes this file. -->
<diagram name="cycle_a" format="1">
  <inport name="u"/>
  <subsystem name="b" file="cycle_b.xml"/>
  <connect from="u" to="b.u"/>
</diagram>
