<?xml version="1.0"?>
<!-- ROBER: Robertson's chemical reaction, 3 stiff ODEs over eleven decades of time, from
     the Test Set for IVP Solvers (Mazzia and Iavernaro, University of Bari; Hairer &
     Wanner, Solving ODEs II, section IV.1). The reference values at t = 1e11 are the Test
     Set's, in tests/ivp/problems.csv; y2 is of order 1e-13 there, so its digits count against
     an absolute floor. -->
<diagram name="rober" format="1">
  <simulation stop="1e11" solver="cvode" rtol="1e-6" atol="1e-20"/>
  <block type="ODE" name="y" states="3" initial="1, 0, 0"
         derivatives="-0.04*x1 + 1e4*x2*x3;
                      0.04*x1 - 1e4*x2*x3 - 3e7*x2^2;
                      3e7*x2^2"/>
  <log signal="y" name="y"/>
</diagram>
