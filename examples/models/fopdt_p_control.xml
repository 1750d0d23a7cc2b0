<?xml version="1.0"?>
<!-- A first-order-plus-dead-time process under proportional control: the textbook model of
     a process plant (a heat exchanger, a conveyor, a mixing tank fed through a pipe).

     The process is K e^(-theta s) / (tau s + 1): a TransportDelay of theta followed by a
     first-order TransferFunction. The controller is u = Kp (r - y), r a unit setpoint from
     t = 0, and nothing has happened before (u = 0 for t < 0: the delay's initial output).
     A delay equation, y'(t) = (K u(t - theta) - y(t)) / tau, is solved interval by
     interval (the method of steps), g = K Kp the loop gain:
       [0, theta]           y = 0 (the process has not yet seen the setpoint)
       [theta, 2 theta]     y = g (1 - e^(-(t - theta)/tau))
       [2 theta, 3 theta]   s = t - 2 theta, a = g (1 - g), b = g^2:
                            y = a + (b/tau) s e^(-s/tau) + (y(2 theta) - a) e^(-s/tau)
     The numbers it must give: y at 3 theta = 6 s (y_end, 0.4011436 here) and y at
     1.5 theta = 3 s (y_probe, 0.1450154). The steady state g/(1 + g) = 0.444 is
     approached with the slow oscillation a dead time brings, which the run's CSV shows.

     The delay's output jumps at theta and the loop passes the jump on as kinks at 2 theta
     and 3 theta: TransportDelay locates all three, so dopri5 steps on them and its
     interpolation of the past never spans one. -->
<diagram name="fopdt_p_control" format="1">
  <parameters>
    <parameter name="K" value="2"/>        <!-- process gain -->
    <parameter name="tau" value="5"/>      <!-- process time constant [s] -->
    <parameter name="theta" value="2"/>    <!-- dead time [s] -->
    <parameter name="Kp" value="0.4"/>     <!-- proportional gain: loop gain K Kp = 0.8 -->
  </parameters>
  <simulation stop="3*theta" solver="dopri5" rtol="1e-10" atol="1e-12"/>

  <block type="Constant" name="setpoint" value="1"/>
  <block type="Sum" name="error" signs="+-"/>
  <block type="Gain" name="controller" gain="Kp"/>
  <block type="TransportDelay" name="dead_time" delay="theta"/>
  <block type="TransferFunction" name="process" numerator="K" denominator="[tau 1]"/>

  <connect from="setpoint" to="error.1"/>
  <connect from="process" to="error.2"/>
  <connect from="error" to="controller"/>
  <connect from="controller" to="dead_time"/>
  <connect from="dead_time" to="process"/>

  <log signal="process" name="y"/>
  <log signal="controller" name="u"/>

  <metric name="y_probe" signal="process" reduce="final" to="1.5*theta"/>
  <metric name="y_end" signal="process" reduce="final"/>
</diagram>
