<?xml version="1.0"?>
<!-- A control valve with an equal-percentage characteristic, opened by a ramp, filling a
     tank.

     The valve's installed characteristic is a table of flow (per unit of its rated flow
     q_max) against opening x (0 shut, 1 fully open): the equal-percentage curve
     q/q_max = 50^(x - 1) from x = 0.1 up, rounded to two figures, and shut at x = 0. A
     Lookup1D interpolates it linearly and clips it outside [0, 1]: an actuator cannot open
     beyond its stroke. The opening is a Ramp from 0 at t0 to 1 at t0 + T_stroke, and on
     (clipped at 1 by the table); the tank's volume is the integral of the flow.

     The numbers it must give, by hand from the table (tests/examples_test.cpp does the same
     sums from its own copy of the table):
       q_probe  the flow at t_probe = t0 + 0.65 T_stroke, x = 0.65, a quarter of the way
                from 0.6 to 0.8: q_max (0.21 + 0.25 (0.46 - 0.21)) = 5.45e-3 m^3/s;
       q_mean   the mean flow over the stroke: with x = (t - t0)/T_stroke it is q_max
                times the area under the table, the trapezoid rule being exact for a
                piecewise-linear curve: q_max * 0.2628 = 5.256e-3 m^3/s;
       volume   at the end, T_full after the stroke at full flow:
                q_max (T_stroke * 0.2628 + T_full) = 0.09256 m^3.
     The area: 0.1 (0 + 0.03)/2 + 0.1 (0.03 + 0.044)/2 + 0.2 (0.044 + 0.096)/2
             + 0.2 (0.096 + 0.21)/2 + 0.2 (0.21 + 0.46)/2 + 0.2 (0.46 + 1)/2 = 0.2628. -->
<diagram name="lookup_actuator" format="1">
  <parameters>
    <parameter name="opening" value="[0 0.1 0.2 0.4 0.6 0.8 1]"/>       <!-- x [-] -->
    <parameter name="flow_pu" value="[0 0.03 0.044 0.096 0.21 0.46 1]"/> <!-- q/q_max [-] -->
    <parameter name="q_max" value="0.02"/>     <!-- rated flow, fully open [m^3/s] -->
    <parameter name="t0" value="1"/>           <!-- the valve starts opening [s] -->
    <parameter name="T_stroke" value="10"/>    <!-- from shut to fully open [s] -->
    <parameter name="T_full" value="2"/>       <!-- then held fully open this long [s] -->
    <parameter name="t_probe" value="t0 + 0.65*T_stroke"/>
  </parameters>
  <!-- The flow is piecewise linear in t and Lookup1D's kinks are zero crossings, so dopri5
       integrates each piece exactly: the numbers are exact to rounding. -->
  <simulation stop="t0 + T_stroke + T_full" solver="dopri5" rtol="1e-10" atol="1e-12"
              max_step="0.05"/>

  <block type="Ramp" name="command" slope="1/T_stroke" start="t0" initial="0"/>
  <block type="Lookup1D" name="valve" breakpoints="opening" table="flow_pu"
         interpolation="linear" extrapolation="clip"/>
  <block type="Gain" name="rated_flow" gain="q_max"/>
  <block type="Integrator" name="tank" initial="0"/>

  <connect from="command" to="valve"/>
  <connect from="valve" to="rated_flow"/>
  <connect from="rated_flow" to="tank"/>

  <log signal="command" name="x"/>
  <log signal="rated_flow" name="q"/>
  <log signal="tank" name="V"/>

  <metric name="q_probe" signal="rated_flow" reduce="final" to="t_probe"/>
  <metric name="q_mean" signal="rated_flow" reduce="mean" from="t0" to="t0 + T_stroke"/>
  <metric name="volume" signal="tank" reduce="final"/>
</diagram>
