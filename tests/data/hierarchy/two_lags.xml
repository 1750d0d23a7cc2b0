<?xml version="1.0"?>
<!-- A test: the lag subsystem used twice, with different parameters. -->
<diagram name="two_lags" format="1">
  <simulation stop="2" step="1e-3"/>
  <block type="Step" name="input" time="0.1"/>
  <subsystem name="first" file="lag.xml">
    <set name="tau" value="0.5"/>
  </subsystem>
  <subsystem name="second" file="lag.xml">
    <set name="tau" value="0.2"/>
    <set name="k" value="2"/>
  </subsystem>
  <connect from="input" to="first.u"/>
  <connect from="first.y" to="second.u"/>
  <log signal="first.y" name="y1"/>
  <log signal="second.y" name="y2"/>
  <log signal="second.error" name="e2"/>
</diagram>
