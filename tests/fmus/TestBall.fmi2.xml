<?xml version="1.0" encoding="UTF-8"?>
<!-- TestBall for FMI 2.0: test material for blockflow's FMU import, written for the project
     (source: test_ball.c). A bouncing ball for model exchange: h' = v, v' = -g, a bounce
     (v = -e v, bounces += 1) at the state event h <= 0, and ticks += 1 at the time events
     k * period. The build compiles the guid below into the binary.
     Value reference = index in ModelVariables. -->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="TestBall"
  guid="{c4c91199-9699-4ffe-9ab2-c7f0d4c789fc}"
  description="Bouncing ball with a state event and a time event (blockflow test FMU)"
  generationTool="blockflow tests/fmus"
  variableNamingConvention="flat"
  numberOfEventIndicators="1">
  <ModelExchange modelIdentifier="TestBall"/>
  <LogCategories>
    <Category name="logEvents" description="Each bounce (while debug logging is on)"/>
    <Category name="logStatusError" description="Errors, with what went wrong"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="3" stepSize="0.01"/>
  <ModelVariables>
    <!-- 1 --><ScalarVariable name="h" valueReference="1" description="Height, starts at h0"
      causality="output" variability="continuous" initial="calculated"><Real reinit="true"/></ScalarVariable>
    <!-- 2 --><ScalarVariable name="der(h)" valueReference="2" description="v (0 at rest)"
      causality="local" variability="continuous" initial="calculated"><Real derivative="1"/></ScalarVariable>
    <!-- 3 --><ScalarVariable name="v" valueReference="3" description="Velocity"
      causality="output" variability="continuous" initial="exact"><Real start="0" reinit="true"/></ScalarVariable>
    <!-- 4 --><ScalarVariable name="der(v)" valueReference="4" description="-g (0 at rest)"
      causality="local" variability="continuous" initial="calculated"><Real derivative="3"/></ScalarVariable>
    <!-- 5 --><ScalarVariable name="g" valueReference="5" description="Gravity"
      causality="parameter" variability="fixed" initial="exact"><Real start="9.81"/></ScalarVariable>
    <!-- 6 --><ScalarVariable name="e" valueReference="6" description="Coefficient of restitution"
      causality="parameter" variability="fixed" initial="exact"><Real start="0.7"/></ScalarVariable>
    <!-- 7 --><ScalarVariable name="h0" valueReference="7" description="Initial height"
      causality="parameter" variability="fixed" initial="exact"><Real start="1"/></ScalarVariable>
    <!-- 8 --><ScalarVariable name="bounces" valueReference="8" description="Bounces so far"
      causality="output" variability="discrete" initial="calculated"><Integer/></ScalarVariable>
    <!-- 9 --><ScalarVariable name="ticks" valueReference="9" description="Multiples of period passed"
      causality="output" variability="discrete" initial="calculated"><Integer/></ScalarVariable>
    <!-- 10 --><ScalarVariable name="period" valueReference="10" description="Period of the time events (&lt;= 0: none)"
      causality="parameter" variability="fixed" initial="exact"><Real start="0.5"/></ScalarVariable>
    <!-- 11 --><ScalarVariable name="indicator" valueReference="11" description="The event indicator: h, or 1 at rest"
      causality="local" variability="continuous" initial="calculated"><Real/></ScalarVariable>
    <!-- 12 --><ScalarVariable name="v_min" valueReference="12" description="A bounce leaving v below this puts the ball to rest"
      causality="parameter" variability="fixed" initial="exact"><Real start="0.001"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="1" dependencies="1"/>
      <Unknown index="3" dependencies="3"/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
    </Outputs>
    <Derivatives>
      <Unknown index="2" dependencies="3"/>
      <Unknown index="4" dependencies=""/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="1" dependencies="7"/>
      <Unknown index="2" dependencies="3"/>
      <Unknown index="4" dependencies="5"/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
