<?xml version="1.0"?>
<!-- A room heated by a heater that a thermostat switches on and off with hysteresis.

     The room is one thermal capacity C [J/K] losing heat to the outside (at T_a) through a
     thermal resistance R_th [K/W]; the heater gives P_h [W] while on (u = 1):
         C dT/dt = P_h u - (T - T_a) / R_th,        tau = R_th C.
     The thermostat is a Relay on the error T_set - T: on when T falls to T_set - h, off
     when it rises to T_set + h (the band 2 h wide).

     While on, T tends to T_on = T_a + P_h R_th; while off, to T_a; each phase is an
     exponential with time constant tau, so the time to go from T1 to T2 toward T_inf is
     tau ln((T_inf - T1) / (T_inf - T2)). From T(0) = T_a = 5 degC the heater is on until
     T reaches T_high = T_set + h:
         t_first_off = tau ln((T_on - T_a) / (T_on - T_high))    = 1491.65 s,
     after which every cycle is the same (it starts and ends at T_high), the limit cycle:
         t_off  = tau ln((T_high - T_a) / (T_low - T_a))          =   66.69 s (cooling),
         t_on   = tau ln((T_on - T_low) / (T_on - T_high))        =  200.67 s (heating),
         period = t_off + t_on                                    =  267.36 s.
     The numbers it must give: first_off (the metric below: the temperature peaks when the
     heater switches off), and the period, between the heater column's switch-offs in the
     CSV (1491.65, 1759.01, 2026.37, ... s). tests/examples_test.cpp computes both from the
     closed forms above. -->
<diagram name="thermostat" format="1">
  <parameters>
    <parameter name="C" value="2e5"/>       <!-- thermal capacity of the room [J/K] -->
    <parameter name="R_th" value="5e-3"/>   <!-- thermal resistance to the outside [K/W] -->
    <parameter name="P_h" value="4000"/>    <!-- heater power [W] -->
    <parameter name="T_a" value="5"/>       <!-- outside temperature [degC] -->
    <parameter name="T0" value="T_a"/>      <!-- room temperature at t = 0 [degC] -->
    <parameter name="T_set" value="20"/>    <!-- setpoint [degC] -->
    <parameter name="h" value="0.5"/>       <!-- half the hysteresis band [K] -->
    <!-- first_off's window ends after the first switch-off (1491.65 s) and before the
         second (1759.01 s): its only peak is the first. -->
    <parameter name="first_window" value="1600"/>
  </parameters>
  <!-- The Relay's switching is a zero crossing: dopri5 ends its step there, so the switch
       times are as accurate as the temperature (rtol 1e-10), not the step. max_step only
       makes the logged curves smooth. -->
  <simulation stop="3000" solver="dopri5" rtol="1e-10" atol="1e-10" max_step="5"/>

  <block type="Constant" name="setpoint" value="T_set"/>
  <block type="Constant" name="outside" value="T_a"/>
  <block type="Sum" name="error" signs="+-"/>
  <block type="Relay" name="thermostat" on_threshold="h" off_threshold="-h"
         on_value="1" off_value="0"/>
  <block type="Gain" name="heater" gain="P_h"/>
  <block type="Sum" name="difference" signs="+-"/>
  <block type="Gain" name="loss" gain="1/R_th"/>
  <block type="Sum" name="net_heat" signs="+-"/>
  <block type="Gain" name="capacity" gain="1/C"/>
  <block type="Integrator" name="room" initial="T0"/>

  <connect from="setpoint" to="error.1"/>
  <connect from="room" to="error.2"/>
  <connect from="error" to="thermostat"/>
  <connect from="thermostat" to="heater"/>
  <connect from="room" to="difference.1"/>
  <connect from="outside" to="difference.2"/>
  <connect from="difference" to="loss"/>
  <connect from="heater" to="net_heat.1"/>
  <connect from="loss" to="net_heat.2"/>
  <connect from="net_heat" to="capacity"/>
  <connect from="capacity" to="room"/>

  <log signal="room" name="T"/>
  <log signal="thermostat" name="heater"/>

  <metric name="first_off" signal="room" reduce="peak_time" to="first_window"/>
  <metric name="T_high" signal="room" reduce="max"/>
  <metric name="T_low" signal="room" reduce="min" from="first_window"/>
</diagram>
