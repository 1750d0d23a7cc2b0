<?xml version="1.0" encoding="UTF-8"?>
<!-- TestLag for FMI 3.0: test material for blockflow's FMU import, written for the project
     (source: test_lag.c). A first-order lag x' = (u - x)/tau, y = x, for model exchange and
     co-simulation (exact steps with u held). The build compiles the instantiationToken below
     into the binary. Value references are those of TestLag.fmi2.xml, plus 0 for time. -->
<fmiModelDescription
  fmiVersion="3.0"
  modelName="TestLag"
  instantiationToken="{267710c0-81df-46fa-8c74-cd08395ac24e}"
  description="First-order lag x' = (u - x)/tau, y = x (blockflow test FMU)"
  generationTool="blockflow tests/fmus"
  variableNamingConvention="flat">
  <ModelExchange modelIdentifier="TestLag"/>
  <CoSimulation modelIdentifier="TestLag" canHandleVariableCommunicationStepSize="true"
    providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" hasEventMode="false"/>
  <LogCategories>
    <Category name="logStatusError" description="Errors, with what went wrong"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="2" stepSize="0.1"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" description="Simulation time"
      causality="independent" variability="continuous"/>
    <Float64 name="tau" valueReference="1" description="Time constant (> 0)"
      causality="parameter" variability="fixed" initial="exact" start="0.5"/>
    <Float64 name="x0" valueReference="2" description="Initial value of x"
      causality="parameter" variability="fixed" initial="exact" start="1"/>
    <Float64 name="u" valueReference="3" description="Input"
      causality="input" variability="continuous" start="0"/>
    <Float64 name="y" valueReference="4" description="Output, = x"
      causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="x" valueReference="5" description="The state"
      causality="local" variability="continuous" initial="calculated"/>
    <Float64 name="der(x)" valueReference="6" description="(u - x)/tau"
      causality="local" variability="continuous" initial="calculated" derivative="5"/>
    <Int32 name="steps" valueReference="7" description="doStep calls made (0 in model exchange)"
      causality="output" variability="discrete" initial="calculated"/>
    <Boolean name="positive" valueReference="8" description="y > 0"
      causality="output" variability="discrete" initial="calculated"/>
    <String name="label" valueReference="9" description="Always lag"
      causality="output" variability="constant" initial="exact">
      <Start value="lag"/>
    </String>
    <Float64 name="fail_at" valueReference="10"
      description="If >= 0: doStep / getContinuousStateDerivatives fail from this time on (-1: never)"
      causality="parameter" variability="fixed" initial="exact" start="-1"/>
  </ModelVariables>
  <ModelStructure>
    <!-- No output depends on the input u: y and positive follow the state x. -->
    <Output valueReference="4" dependencies="5"/>
    <Output valueReference="7" dependencies=""/>
    <Output valueReference="8" dependencies="5"/>
    <Output valueReference="9" dependencies=""/>
    <ContinuousStateDerivative valueReference="6" dependencies="3 5"/>
    <InitialUnknown valueReference="4" dependencies="2"/>
    <InitialUnknown valueReference="5" dependencies="2"/>
    <InitialUnknown valueReference="6" dependencies="1 2 3"/>
    <InitialUnknown valueReference="7" dependencies=""/>
    <InitialUnknown valueReference="8" dependencies="2"/>
  </ModelStructure>
</fmiModelDescription>
