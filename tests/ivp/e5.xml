<?xml version="1.0"?>
<!-- E5: the pyrolysis of a chemical, 4 stiff ODEs over 13 decades of time, from the Test Set
     for IVP Solvers (F. Mazzia and F. Iavernaro, University of Bari; problem E5, from the
     stiff DETEST set of Enright, Hull and Lindberg, 1975; Hairer & Wanner, Solving ODEs II,
     section IV.10). A robustness test: the concentrations fall to 1e-22 and below, where a
     solver without a tight atol returns negative ones. As the Test Set's e5.f writes it, with
     p1 = A x1, p2 = B x1 x3, p3 = CM x2 x3, p4 = C x4:
         x1' = -p1 - p2,  x2' = p1 - p3,  x4' = p2 - p4,  x3' = x2' - x4'.
     The reference values at t = 1e13 are the Test Set's (e5.f, solut: RADAU in extended
     precision, uround 1.01e-19, rtol = 1.1e-18, atol = 1.1e-40), in
     tests/ivp/problems.csv. -->
<diagram name="e5" format="1">
  <parameters>
    <parameter name="A" value="7.89e-10"/>
    <parameter name="B" value="1.1e7"/>
    <parameter name="CM" value="1.13e9"/>
    <parameter name="C" value="1.13e3"/>
  </parameters>
  <simulation stop="1e13" solver="cvode" rtol="1e-6" atol="1e-26"/>
  <block type="ODE" name="y" states="4" initial="1.76e-3, 0, 0, 0"
         derivatives="-A*x1 - B*x1*x3;
                      A*x1 - CM*x2*x3;
                      (A*x1 - CM*x2*x3) - (B*x1*x3 - C*x4);
                      B*x1*x3 - C*x4"/>
  <log signal="y" name="y"/>
</diagram>
