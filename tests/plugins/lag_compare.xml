<!-- The lag of lag_plugin.cpp beside the built-in blocks wired as the same lag,
     x' = 2 (u - x): the two logged columns must be equal. -->
<diagram name="lag" format="1">
  <simulation stop="2" solver="dopri5" rtol="1e-9"/>
  <block type="Sine" name="u" frequency="1"/>
  <block type="PluginLag" name="plugin" k="2" x0="0.5"/>
  <connect from="u" to="plugin"/>
  <block type="Sum" name="error" signs="+-"/>
  <block type="Gain" name="k" gain="2"/>
  <block type="Integrator" name="builtin" initial="0.5"/>
  <connect from="u" to="error.1"/>
  <connect from="builtin" to="error.2"/>
  <connect from="error" to="k"/>
  <connect from="k" to="builtin"/>
  <log signal="plugin" name="plugin"/>
  <log signal="builtin" name="builtin"/>
</diagram>
