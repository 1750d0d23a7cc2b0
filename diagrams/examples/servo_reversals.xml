<?xml version="1.0"?>
<!-- The paper's servo (diagrams/servo_lugre.xml) driven open-loop by 0.5 sin(10 pi t) N·m:
     it reverses 20 times in 2 s, each time through LuGre's stick-slip. The solver tests
     and benchmarks use it to compare the solvers. -->
<diagram name="servo_reversals" format="1">
  <simulation stop="2" solver="dopri5" rtol="1e-8" atol="1e-11"/>
  <block type="Sine" name="torque" amplitude="0.5" frequency="5"/>
  <subsystem name="plant" file="../servo_lugre.xml"/>
  <connect from="torque" to="plant.u"/>
  <log signal="plant.theta" name="theta" every="1e-3"/>
  <log signal="plant.omega" name="omega" every="1e-3"/>
</diagram>
