<?xml version="1.0"?>
<!-- POLLU: the chemical reaction part of the air pollution model of the Dutch National
     Institute of Public Health and Environmental Protection (RIVM), 25 reactions among 20
     species, from the Test Set for IVP Solvers (F. Mazzia and F. Iavernaro, University of
     Bari; problem POLLU, after J. G. Verwer, SIAM J. Sci. Comput. 15 (1994) 1243-1259).
     Written here reaction by reaction: r1 = k1 x1, r2 = k2 x2 x4, ... as in the Test Set's
     pollu.f, each derivative the sum of the rates that make and take its species. The
     reference values at t = 60 are the Test Set's (pollu.f, solut: RADAU5 in the double
     precision of a Cray C90, uround 1.01e-19, rtol = atol = 1.1e-18), in
     tests/ivp/problems.csv. -->
<diagram name="pollu" format="1">
  <parameters>
    <parameter name="k1" value="0.35"/>
    <parameter name="k2" value="26.6"/>
    <parameter name="k3" value="1.23e4"/>
    <parameter name="k4" value="0.00086"/>
    <parameter name="k5" value="0.00082"/>
    <parameter name="k6" value="1.5e4"/>
    <parameter name="k7" value="0.00013"/>
    <parameter name="k8" value="2.4e4"/>
    <parameter name="k9" value="1.65e4"/>
    <parameter name="k10" value="9000"/>
    <parameter name="k11" value="0.022"/>
    <parameter name="k12" value="1.2e4"/>
    <parameter name="k13" value="1.88"/>
    <parameter name="k14" value="1.63e4"/>
    <parameter name="k15" value="4.8e6"/>
    <parameter name="k16" value="0.00035"/>
    <parameter name="k17" value="0.0175"/>
    <parameter name="k18" value="1e8"/>
    <parameter name="k19" value="4.44e11"/>
    <parameter name="k20" value="1240"/>
    <parameter name="k21" value="2.1"/>
    <parameter name="k22" value="5.78"/>
    <parameter name="k23" value="0.0474"/>
    <parameter name="k24" value="1780"/>
    <parameter name="k25" value="3.12"/>
  </parameters>
  <simulation stop="60" solver="cvode" rtol="1e-6" atol="1e-10"/>
  <block type="ODE" name="y" states="20" initial="0, 0.2, 0, 0.04, 0, 0, 0.1, 0.3, 0.01, 0, 0, 0, 0, 0, 0, 0, 0.007, 0, 0, 0"
         derivatives="-k1*x1 - k10*x11*x1 - k14*x1*x6 - k23*x1*x4 - k24*x19*x1 + k2*x2*x4 + k3*x5*x2 + k9*x11*x2 + k11*x13 + k12*x10*x2 + k22*x19 + k25*x20;
                      -k2*x2*x4 - k3*x5*x2 - k9*x11*x2 - k12*x10*x2 + k1*x1 + k21*x19;
                      -k15*x3 + k1*x1 + k17*x4 + k19*x16 + k22*x19;
                      -k2*x2*x4 - k16*x4 - k17*x4 - k23*x1*x4 + k15*x3;
                      -k3*x5*x2 + k4*x7 + k4*x7 + k6*x7*x6 + k7*x9 + k13*x14 + k20*x17*x6;
                      -k6*x7*x6 - k8*x9*x6 - k14*x1*x6 - k20*x17*x6 + k3*x5*x2 + k18*x16 + k18*x16;
                      -k4*x7 - k5*x7 - k6*x7*x6 + k13*x14;
                      k4*x7 + k5*x7 + k6*x7*x6 + k7*x9;
                      -k7*x9 - k8*x9*x6;
                      -k12*x10*x2 + k7*x9 + k9*x11*x2;
                      -k9*x11*x2 - k10*x11*x1 + k8*x9*x6 + k11*x13;
                      k9*x11*x2;
                      -k11*x13 + k10*x11*x1;
                      -k13*x14 + k12*x10*x2;
                      k14*x1*x6;
                      -k18*x16 - k19*x16 + k16*x4;
                      -k20*x17*x6;
                      k20*x17*x6;
                      -k21*x19 - k22*x19 - k24*x19*x1 + k23*x1*x4 + k25*x20;
                      -k25*x20 + k24*x19*x1"/>
  <log signal="y" name="y"/>
</diagram>
