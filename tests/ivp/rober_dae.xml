<?xml version="1.0"?>
<!-- ROBER as a DAE of index 1: Robertson's chemical reaction with its third equation
     replaced by the conservation of mass, y1 + y2 + y3 = 1 (the form IDA's own example
     takes, after Hairer & Wanner, Solving ODEs II, section VI.1). y1 and y2 are the ODE
     block's states; y3 is an AlgebraicConstraint's output z, which drives
     y1 + y2 + z - 1 to zero. Under ida, z is an algebraic variable of the DAE; under the
     other solvers, a Newton solve at every evaluation. The reference values at t = 1e11
     are those of ROBER (tests/ivp/problems.csv). -->
<diagram name="rober_dae" format="1">
  <simulation stop="1e11" solver="ida" rtol="1e-6" atol="1e-20"/>
  <block type="ODE" name="kinetics" states="2" initial="1, 0" inputs="1"
         derivatives="-0.04*x1 + 1e4*x2*u;
                      0.04*x1 - 1e4*x2*u - 3e7*x2^2"/>
  <block type="AlgebraicConstraint" name="y3" initial_guess="0"/>
  <block type="Mux" name="y" inputs="2"/>
  <block type="Fcn" name="mass" expression="u1 + u2 + u3 - 1"/>
  <connect from="y3" to="kinetics"/>
  <connect from="kinetics" to="y.1"/>
  <connect from="y3" to="y.2"/>
  <connect from="y" to="mass"/>
  <connect from="mass" to="y3"/>
  <log signal="y" name="y"/>
</diagram>
