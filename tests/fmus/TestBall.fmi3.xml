<?xml version="1.0" encoding="UTF-8"?>
<!-- TestBall for FMI 3.0: test material for blockflow's FMU import, written for the project
     (source: test_ball.c). A bouncing ball for model exchange: h' = v, v' = -g, a bounce
     (v = -e v, bounces += 1) at the state event h <= 0, and ticks += 1 at the time events
     k * period. The build compiles the instantiationToken below into the binary.
     Value references are those of TestBall.fmi2.xml, plus 0 for time. -->
<fmiModelDescription
  fmiVersion="3.0"
  modelName="TestBall"
  instantiationToken="{25795028-84c1-430e-97a0-044e8e00c151}"
  description="Bouncing ball with a state event and a time event (blockflow test FMU)"
  generationTool="blockflow tests/fmus"
  variableNamingConvention="flat">
  <ModelExchange modelIdentifier="TestBall"/>
  <LogCategories>
    <Category name="logEvents" description="Each bounce (while debug logging is on)"/>
    <Category name="logStatusError" description="Errors, with what went wrong"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="3" stepSize="0.01"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" description="Simulation time"
      causality="independent" variability="continuous"/>
    <Float64 name="h" valueReference="1" description="Height, starts at h0"
      causality="output" variability="continuous" initial="calculated" reinit="true"/>
    <Float64 name="der(h)" valueReference="2" description="v (0 at rest)"
      causality="local" variability="continuous" initial="calculated" derivative="1"/>
    <Float64 name="v" valueReference="3" description="Velocity"
      causality="output" variability="continuous" initial="exact" start="0" reinit="true"/>
    <Float64 name="der(v)" valueReference="4" description="-g (0 at rest)"
      causality="local" variability="continuous" initial="calculated" derivative="3"/>
    <Float64 name="g" valueReference="5" description="Gravity"
      causality="parameter" variability="fixed" initial="exact" start="9.81"/>
    <Float64 name="e" valueReference="6" description="Coefficient of restitution"
      causality="parameter" variability="fixed" initial="exact" start="0.7"/>
    <Float64 name="h0" valueReference="7" description="Initial height"
      causality="parameter" variability="fixed" initial="exact" start="1"/>
    <Int32 name="bounces" valueReference="8" description="Bounces so far"
      causality="output" variability="discrete" initial="calculated"/>
    <Int32 name="ticks" valueReference="9" description="Multiples of period passed"
      causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="period" valueReference="10" description="Period of the time events (&lt;= 0: none)"
      causality="parameter" variability="fixed" initial="exact" start="0.5"/>
    <Float64 name="indicator" valueReference="11" description="The event indicator: h, or 1 at rest"
      causality="local" variability="continuous" initial="calculated"/>
    <Float64 name="v_min" valueReference="12" description="A bounce leaving v below this puts the ball to rest"
      causality="parameter" variability="fixed" initial="exact" start="0.001"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="1" dependencies="1"/>
    <Output valueReference="3" dependencies="3"/>
    <Output valueReference="8" dependencies=""/>
    <Output valueReference="9" dependencies=""/>
    <ContinuousStateDerivative valueReference="2" dependencies="3"/>
    <ContinuousStateDerivative valueReference="4" dependencies=""/>
    <InitialUnknown valueReference="1" dependencies="7"/>
    <InitialUnknown valueReference="2" dependencies="3"/>
    <InitialUnknown valueReference="4" dependencies="5"/>
    <InitialUnknown valueReference="8" dependencies=""/>
    <InitialUnknown valueReference="9" dependencies=""/>
    <EventIndicator valueReference="11" dependencies="1"/>
  </ModelStructure>
</fmiModelDescription>
