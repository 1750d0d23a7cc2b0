<?xml version="1.0"?>
<!-- HIRES: "High Irradiance RESponse" of photomorphogenesis, 8 stiff ODEs, from the Test Set
     for IVP Solvers (F. Mazzia and F. Iavernaro, University of Bari; problem HIRES, after
     Schaefer 1975; Hairer & Wanner, Solving ODEs II, section IV.10). The reference values
     at t = 321.8122 are the Test Set's (hiressol: RADAU5 in quadruple precision,
     rtol = atol = 1.1e-18), in tests/ivp/problems.csv. -->
<diagram name="hires" format="1">
  <simulation stop="321.8122" solver="cvode" rtol="1e-6" atol="1e-10"/>
  <block type="ODE" name="y" states="8" initial="1, 0, 0, 0, 0, 0, 0, 0.0057"
         derivatives="-1.71*x1 + 0.43*x2 + 8.32*x3 + 0.0007;
                      1.71*x1 - 8.75*x2;
                      -10.03*x3 + 0.43*x4 + 0.035*x5;
                      8.32*x2 + 1.71*x3 - 1.12*x4;
                      -1.745*x5 + 0.43*x6 + 0.43*x7;
                      -280*x6*x8 + 0.69*x4 + 1.71*x5 - 0.43*x6 + 0.69*x7;
                      280*x6*x8 - 1.81*x7;
                      -280*x6*x8 + 1.81*x7"/>
  <log signal="y" name="y"/>
</diagram>
