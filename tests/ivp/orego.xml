<?xml version="1.0"?>
<!-- OREGO: the Oregonator, Field and Noyes' model of the Belousov-Zhabotinskii reaction,
     3 stiff ODEs with a limit cycle, from the Test Set for IVP Solvers (Mazzia and
     Iavernaro, University of Bari; Hairer & Wanner, Solving ODEs II, section IV.1). The
     reference values at t = 360 are the Test Set's, in tests/ivp/problems.csv. -->
<diagram name="orego" format="1">
  <simulation stop="360" solver="cvode" rtol="1e-6" atol="1e-8"/>
  <block type="ODE" name="y" states="3" initial="1, 2, 3"
         derivatives="77.27*(x2 + x1*(1 - 8.375e-6*x1 - x2));
                      (x3 - (1 + x1)*x2)/77.27;
                      0.161*(x1 - x3)"/>
  <log signal="y" name="y"/>
</diagram>
