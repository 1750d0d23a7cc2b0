<?xml version="1.0"?>
<!-- The servo of the paper, eqs. (1)-(4): J theta'' = u - F, with F from the LuGre model.
     A subsystem: use it with <subsystem name="plant" file="servo_lugre.xml"/>, drive
     plant.u, read plant.theta and plant.omega. Its parameters default to the paper's values. -->
<diagram name="servo_lugre" format="1">
  <parameters>
    <parameter name="J" value="0.01"/>
    <parameter name="sigma0" value="260"/>
    <parameter name="sigma1" value="2.5"/>
    <parameter name="sigma2" value="0.02"/>
    <parameter name="Fc" value="0.28"/>
    <parameter name="Fs" value="0.34"/>
    <parameter name="vs" value="0.01"/>
  </parameters>
  <inport name="u"/>
  <outport name="theta"/>
  <outport name="omega"/>
  <block type="Sum" name="torque" signs="+-"/>
  <block type="Inertia" name="load" J="J"/>
  <block type="LuGreFriction" name="friction" sigma0="sigma0" sigma1="sigma1" sigma2="sigma2"
         Fc="Fc" Fs="Fs" vs="vs"/>
  <connect from="u" to="torque.1"/>
  <connect from="friction" to="torque.2"/>
  <connect from="torque" to="load"/>
  <connect from="load.omega" to="friction"/>
  <connect from="load.theta" to="theta"/>
  <connect from="load.omega" to="omega"/>
</diagram>
