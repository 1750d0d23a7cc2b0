<?xml version="1.0"?>
<!-- A test input: 1/(1 - t) becomes infinite at t = 1, where the run must stop. -->
<diagram name="divide_by_zero" format="1">
  <simulation stop="2" step="0.25"/>
  <block type="Constant" name="one" value="1"/>
  <block type="Clock" name="t"/>
  <block type="Sum" name="gap" signs="+-"/>
  <block type="Product" name="ratio" ops="*/"/>
  <connect from="one" to="gap.1"/>
  <connect from="t" to="gap.2"/>
  <connect from="one" to="ratio.1"/>
  <connect from="gap" to="ratio.2"/>
  <log signal="ratio" name="r"/>
</diagram>
