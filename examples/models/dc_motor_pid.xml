<?xml version="1.0"?>
<!-- Speed control of a DC motor: a PID on the speed error drives the armature voltage.

     The motor (armature inductance L, resistance R; rotor inertia J, viscous friction b;
     torque constant = back-EMF constant Kt) is
         L di/dt = v - R i - Kt w,      J dw/dt = Kt i - b w,
     so from voltage v to speed w
         W(s)/V(s) = Kt / ((J s + b)(L s + R) + Kt^2)
                   = Kt / (J L s^2 + (J R + b L) s + (b R + Kt^2)),
     one TransferFunction block. The numbers are the University of Michigan's "Control
     Tutorials for MATLAB" DC motor speed example, and so are the PID gains (Kp = 100,
     Ki = 200, Kd = 10), here with the derivative filtered, D N s/(s + N), as the PID block
     does (N = 100 1/s).

     The reference steps from 0 to w_ref = 1 rad/s at t_step. The numbers it must give:
       w_probe  the speed t_probe = 0.2 s after the step,
       w_final  the speed at the end of the run (integral action: w_ref, but for the
                2.8e-8 that the slowest closed-loop pole, -3.14 1/s, leaves after 5 s),
       ise      the integral of e^2 over the run.
     The closed loop is linear (states i, w, the PID's integrator z and filter f), so all
     three have closed forms: with x' = A x + B r and r = w_ref after the step,
       x(t) = x_inf + e^(A (t - t_step)) (0 - x_inf),   x_inf = -A^-1 B w_ref,
       ise  = x0' (P - e^(A'T) P e^(AT)) x0,  x0 = -x_inf,  A'P + PA = -C'C,
     T the time from the step to the end. tests/examples_test.cpp computes them from the
     physical equations above (not from this file's polynomial) with Eigen and compares:
     w_probe = 0.958963 rad/s, w_final = 1.000000028 rad/s, ise = 0.0297666 (rad/s)^2 s
     (examples/models/README.md). -->
<diagram name="dc_motor_pid" format="1">
  <parameters>
    <parameter name="J" value="0.01"/>     <!-- rotor inertia [kg m^2] -->
    <parameter name="b" value="0.1"/>      <!-- viscous friction [N m s] -->
    <parameter name="Kt" value="0.01"/>    <!-- torque constant = back-EMF constant [N m/A] -->
    <parameter name="R" value="1"/>        <!-- armature resistance [ohm] -->
    <parameter name="L" value="0.5"/>      <!-- armature inductance [H] -->
    <parameter name="Kp" value="100"/>     <!-- proportional gain [V s/rad] -->
    <parameter name="Ki" value="200"/>     <!-- integral gain [V/rad] -->
    <parameter name="Kd" value="10"/>      <!-- derivative gain [V s^2/rad] -->
    <parameter name="N" value="100"/>      <!-- derivative filter [1/s] -->
    <parameter name="w_ref" value="1"/>    <!-- reference speed [rad/s] -->
    <parameter name="t_step" value="0.5"/> <!-- when the reference steps [s] -->
    <parameter name="t_probe" value="0.2"/><!-- w_probe: this long after the step [s] -->
  </parameters>
  <!-- Error-controlled, tight: the checks hold the numbers to 1e-9, ten times rtol (1e-10).
       max_step only makes the logged curves smooth. -->
  <simulation stop="5.5" solver="dopri5" rtol="1e-10" atol="1e-12" max_step="0.01"/>

  <block type="Step" name="reference" time="t_step" before="0" after="w_ref"/>
  <block type="Sum" name="error" signs="+-"/>
  <block type="PID" name="controller" P="Kp" I="Ki" D="Kd" N="N"/>
  <block type="TransferFunction" name="motor" numerator="Kt"
         denominator="J*L, J*R + b*L, b*R + Kt^2"/>

  <connect from="reference" to="error.1"/>
  <connect from="motor" to="error.2"/>
  <connect from="error" to="controller"/>
  <connect from="controller" to="motor"/>

  <log signal="reference" name="w_ref"/>
  <log signal="motor" name="w"/>
  <log signal="error" name="e"/>
  <log signal="controller" name="v"/>

  <metric name="w_probe" signal="motor" reduce="final" to="t_step + t_probe"/>
  <metric name="w_final" signal="motor" reduce="final"/>
  <metric name="ise" signal="error" reduce="ise"/>
</diagram>
