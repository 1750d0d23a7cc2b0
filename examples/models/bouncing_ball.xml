<?xml version="1.0"?>
<!-- A ball dropped from h0 bounces on the floor, losing a share of its speed at each impact:
         h' = v,   v' = -g,   v <- -e v  where h falls through 0.
     The velocity's Integrator is reset on the falling edge of h, to -e times its own state
     (initial_source="external", the reset value from output `state`): an event, located as
     the crossing of h through 0, with no stiff spring standing in for the floor
     (docs/events.md).

     Between impacts the flight is a parabola. The first impact is at t1 = sqrt(2 h0/g), at
     speed v1 = g t1; the n-th flight after it lasts 2 e^n v1/g, so the impacts are at
         t_(n+1) = t_n + 2 e^n v1 / g,
     and they accumulate at t_inf = t1 (1 + 2 e/(1 - e)) = 12.8506 s: infinitely many
     bounces in finite time (Zeno behaviour). The run ends before that, with a Stop block,
     once the ball's energy per mass E = v^2/2 + g h falls below E_stop: E drops by e^2 at
     each impact, from g h0, so below 1 J/kg after the 11th impact, at
     t_11 = 11.624080202985532 s, the metric `t_end` (the time of the last row; to a few
     ulps), and the highest point after the first impact is e^2 h0 = 6.4 m, the metric
     `h_max_after_first`. tests/examples_test.cpp computes both, and counts the impacts
     (each two rows at one time: just before and just after the reset). -->
<diagram name="bouncing_ball" format="1">
  <parameters>
    <parameter name="g" value="9.81"/>     <!-- gravity [m/s^2] -->
    <parameter name="e" value="0.8"/>      <!-- coefficient of restitution -->
    <parameter name="h0" value="10"/>      <!-- drop height [m] -->
    <parameter name="E_stop" value="1"/>   <!-- stop below this energy [J/kg] -->
  </parameters>
  <!-- max_step: rows close enough for a smooth picture (the parabolas need no small steps) -->
  <simulation stop="20" solver="dopri5" rtol="1e-10" atol="1e-12" max_step="0.01"/>

  <block type="Constant" name="gravity" value="-g"/>
  <block type="Integrator" name="v" initial="0" reset="falling" initial_source="external"
         state_port="on"/>
  <block type="Integrator" name="h" initial="h0"/>
  <block type="Gain" name="bounce" gain="-e"/>
  <block type="Fcn" name="energy" inputs="2" expression="u1^2/2 + g*u2"/>
  <block type="CompareToConstant" name="at_rest" operator="&lt;" constant="E_stop"/>
  <block type="Stop" name="stop"/>
  <block type="Clock" name="clock"/>

  <connect from="gravity" to="v.u"/>
  <connect from="v.y" to="h.u"/>
  <connect from="h" to="v.reset"/>          <!-- an impact: h falling through 0 -->
  <connect from="v.state" to="bounce"/>     <!-- the reset value: -e v -->
  <connect from="bounce" to="v.x0"/>
  <connect from="v.y" to="energy.u1"/>
  <connect from="h" to="energy.u2"/>
  <connect from="energy" to="at_rest"/>
  <connect from="at_rest" to="stop"/>

  <log signal="h" name="h"/>
  <log signal="v.y" name="v"/>
  <log signal="energy" name="E"/>

  <metric name="t_end" signal="clock" reduce="final"/>
  <metric name="h_max_after_first" signal="h" reduce="max" from="1.5"/>

  <figure name="ball" file="bouncing_ball.png" title="A bouncing ball: the velocity reset at each impact">
    <plot signals="h" ylabel="height [m]"/>
    <plot signals="v" ylabel="velocity [m/s]"/>
  </figure>
</diagram>
