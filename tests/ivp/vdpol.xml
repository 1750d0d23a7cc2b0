<?xml version="1.0"?>
<!-- VDPOL: the Van der Pol oscillator with mu = 1000, unscaled: x1' = x2,
     x2' = mu (1 - x1^2) x2 - x1, from (2, 0) to t = 2000, two relaxation oscillations.
     The Test Set for IVP Solvers (Mazzia and Iavernaro, University of Bari; Hairer &
     Wanner, Solving ODEs II, section IV.10) writes it scaled (t/mu, mu x2, eps = 1/mu^2)
     and gives y = (1.706167732170483, -0.8928097010247975) at its t = 2: here
     x = (1.706167732170483, -0.8928097010247975e-3) at t = 2000, in tests/ivp/problems.csv. -->
<diagram name="vdpol" format="1">
  <parameters><parameter name="mu" value="1000"/></parameters>
  <simulation stop="2000" solver="cvode" rtol="1e-6" atol="1e-8"/>
  <block type="ODE" name="y" states="2" initial="2, 0"
         derivatives="x2; mu*(1 - x1^2)*x2 - x1"/>
  <log signal="y" name="y"/>
</diagram>
