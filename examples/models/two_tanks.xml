<?xml version="1.0"?>
<!-- Two tanks of equal area A, joined at the bottom by a pipe whose head loss is quadratic
     in the flow q (turbulent): the flow is what makes the loss equal the difference of the
     levels, an algebraic relation, not a formula for q:
         A h1' = -q,   A h2' = q,   0 = h1 - h2 - r q |q|.
     The AlgebraicConstraint's z is q; its input f is the Fcn's h1 - h2 - r q |q|, which it
     drives to zero. ida integrates q with the levels (a DAE of index 1); every other solver
     finds it by Newton's method at each evaluation (docs/solvers.md).

     The difference d = h1 - h2 falls as d' = -(2/A) sqrt(d/r), so sqrt(d) falls linearly:
         sqrt(d(t)) = sqrt(d0) - t/(A sqrt(r)),
     and the levels meet at T = A sqrt(r d0) = 10 s. At t = 8 s, d = 0.04 m, q = sqrt(d/r)
     = 0.02 m^3/s, h1 = (h10 + h20 + d)/2 = 1.52 m; the total h1 + h2 = 3 m is kept
     throughout (the metrics; tests/examples_test.cpp computes each). The run stops short of T:
     as q goes to 0 so does the constraint's slope 2 r |q|, and at q = 0 it has none. -->
<diagram name="two_tanks" format="1">
  <parameters>
    <parameter name="A" value="1"/>      <!-- each tank's area [m^2] -->
    <parameter name="r" value="100"/>    <!-- the pipe's loss: head = r q|q| [s^2/m^5] -->
    <parameter name="h10" value="2"/>    <!-- the levels at the start [m] -->
    <parameter name="h20" value="1"/>
  </parameters>
  <simulation stop="8" solver="ida" rtol="1e-10" atol="1e-12"/>

  <block type="Integrator" name="h1" initial="h10"/>
  <block type="Integrator" name="h2" initial="h20"/>
  <block type="Gain" name="out_of_1" gain="-1/A"/>
  <block type="Gain" name="into_2" gain="1/A"/>
  <block type="AlgebraicConstraint" name="q" initial_guess="0.1"/>
  <block type="Fcn" name="loss" inputs="3" expression="u1 - u2 - r*u3*abs(u3)"/>
  <block type="Sum" name="total" signs="++"/>

  <connect from="q" to="out_of_1"/>
  <connect from="q" to="into_2"/>
  <connect from="out_of_1" to="h1"/>
  <connect from="into_2" to="h2"/>
  <connect from="h1" to="loss.u1"/>
  <connect from="h2" to="loss.u2"/>
  <connect from="q" to="loss.u3"/>
  <connect from="loss" to="q"/>
  <connect from="h1" to="total.1"/>
  <connect from="h2" to="total.2"/>

  <log signal="h1" name="h1"/>
  <log signal="h2" name="h2"/>
  <log signal="q" name="q"/>

  <metric name="h1_end" signal="h1" reduce="final"/>
  <metric name="q_end" signal="q" reduce="final"/>
  <metric name="total_min" signal="total" reduce="min"/>
  <metric name="total_max" signal="total" reduce="max"/>
</diagram>
