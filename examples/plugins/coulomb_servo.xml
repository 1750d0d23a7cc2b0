<?xml version="1.0"?>
<!-- The paper's servo, J theta'' = u - F, under a sine torque: once with the classic static
     friction model of the friction_models plugin, once with the built-in LuGre model (the
     same Fc, Fs, vs and sigma2). It needs the friction_models plugin of this folder loaded;
     docs/plugins.md shows how to build and load it. -->
<diagram name="coulomb_servo" format="1">
  <requires plugin="friction_models"/>
  <parameters>
    <parameter name="J" value="0.01"/>
    <parameter name="Fc" value="0.28"/>
    <parameter name="Fs" value="0.34"/>
    <parameter name="vs" value="0.01"/>
    <parameter name="sigma2" value="0.02"/>
    <parameter name="bias" value="0"/>       <!-- torque = bias + amplitude sin(2 pi f t) -->
    <parameter name="amplitude" value="0.5"/>
    <parameter name="f" value="0.5"/>
    <parameter name="omega0" value="0"/>
  </parameters>
  <simulation stop="4" solver="dopri5" rtol="1e-8" atol="1e-10" max_step="1e-3"/>

  <block type="Sine" name="torque" amplitude="amplitude" frequency="f" bias="bias"/>

  <block type="StribeckFriction" name="coulomb" Fc="Fc" Fs="Fs" vs="vs" sigma2="sigma2"/>
  <block type="Sum" name="coulomb_net" signs="+-"/>
  <block type="Inertia" name="coulomb_load" J="J" omega0="omega0"/>
  <connect from="torque" to="coulomb_net.1"/>
  <connect from="coulomb" to="coulomb_net.2"/>
  <connect from="coulomb_net" to="coulomb_load"/>
  <connect from="coulomb_load.omega" to="coulomb.velocity"/>
  <connect from="torque" to="coulomb.applied"/>

  <block type="LuGreFriction" name="lugre" Fc="Fc" Fs="Fs" vs="vs" sigma2="sigma2"/>
  <block type="Sum" name="lugre_net" signs="+-"/>
  <block type="Inertia" name="lugre_load" J="J" omega0="omega0"/>
  <connect from="torque" to="lugre_net.1"/>
  <connect from="lugre" to="lugre_net.2"/>
  <connect from="lugre_net" to="lugre_load"/>
  <connect from="lugre_load.omega" to="lugre"/>

  <log signal="torque" name="u" every="0.01"/>
  <log signal="coulomb_load.omega" name="omega_coulomb" every="0.01"/>
  <log signal="lugre_load.omega" name="omega_lugre" every="0.01"/>
  <log signal="coulomb" name="F_coulomb" every="0.01"/>
  <log signal="lugre" name="F_lugre" every="0.01"/>
</diagram>
