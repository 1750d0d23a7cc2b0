<?xml version="1.0"?>
<!-- A room with an on-off thermostat, from the C plugin thermostat.c of this folder (built
     and loaded as docs/plugins.md shows). From 15 degC in 10 degC outside, the heater (a
     20 K rise) warms the room to 21 degC at t = 600 ln(15/9) = 306.5 s; from then on it
     cycles between 19 and 21 degC, 600 ln(11/9) = 120.4 s each way. -->
<diagram name="thermostat_room" format="1">
  <requires plugin="thermostat"/>
  <parameters>
    <parameter name="outside" value="10"/>
  </parameters>
  <simulation stop="1800" solver="dopri5" rtol="1e-9" atol="1e-9"/>

  <block type="Constant" name="ambient" value="outside"/>
  <block type="Thermostat" name="room" tau="600" gain="20" low="19" high="21" T0="15"/>
  <connect from="ambient" to="room.ambient"/>

  <log signal="room.T" name="T"/>
  <log signal="room.heater" name="heater"/>
</diagram>
