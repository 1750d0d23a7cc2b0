<?xml version="1.0"?>
<!-- A test: subsystems three deep, inline, each scaling by its own parameter; the innermost
     also uses 'offset' from the diagram, the nearest scope that defines it. -->
<diagram name="nested" format="1">
  <parameters>
    <parameter name="offset" value="0.5"/>
    <parameter name="k" value="2"/>
  </parameters>
  <simulation stop="0.01" step="0.01"/>
  <block type="Constant" name="one" value="1"/>
  <subsystem name="a">
    <parameters><parameter name="k" value="3"/></parameters>
    <inport name="in"/>
    <outport name="out"/>
    <block type="Gain" name="g" gain="k"/>
    <subsystem name="b">
      <parameters><parameter name="k" value="5"/></parameters>
      <inport name="in"/>
      <outport name="out"/>
      <block type="Gain" name="g" gain="k"/>
      <subsystem name="c">
        <parameters><parameter name="k" value="7"/></parameters>
        <inport name="in"/>
        <outport name="out"/>
        <block type="Gain" name="g" gain="k + offset"/>
        <connect from="in" to="g"/>
        <connect from="g" to="out"/>
      </subsystem>
      <connect from="in" to="g"/>
      <connect from="g" to="c.in"/>
      <connect from="c.out" to="out"/>
    </subsystem>
    <connect from="in" to="g"/>
    <connect from="g" to="b.in"/>
    <connect from="b.out" to="out"/>
  </subsystem>
  <block type="Gain" name="outer" gain="k"/>
  <connect from="one" to="a.in"/>
  <connect from="a.out" to="outer"/>
  <log signal="outer" name="y"/>
  <log signal="a.b.c.g" name="innermost"/>
  <log signal="a.b.out" name="middle"/>
</diagram>
