<?xml version="1.0" encoding="UTF-8"?>
<!-- TestLag for FMI 2.0: test material for blockflow's FMU import, written for the project
     (source: test_lag.c). A first-order lag x' = (u - x)/tau, y = x, for model exchange and
     co-simulation (exact steps with u held). The build compiles the guid below into the binary.
     Value reference = index in ModelVariables. -->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="TestLag"
  guid="{60c2dce4-66df-4108-a580-21ccca7195ed}"
  description="First-order lag x' = (u - x)/tau, y = x (blockflow test FMU)"
  generationTool="blockflow tests/fmus"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="TestLag"/>
  <CoSimulation modelIdentifier="TestLag" canHandleVariableCommunicationStepSize="true"/>
  <LogCategories>
    <Category name="logStatusError" description="Errors, with what went wrong"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="2" stepSize="0.1"/>
  <ModelVariables>
    <!-- 1 --><ScalarVariable name="tau" valueReference="1" description="Time constant (> 0)"
      causality="parameter" variability="fixed" initial="exact"><Real start="0.5"/></ScalarVariable>
    <!-- 2 --><ScalarVariable name="x0" valueReference="2" description="Initial value of x"
      causality="parameter" variability="fixed" initial="exact"><Real start="1"/></ScalarVariable>
    <!-- 3 --><ScalarVariable name="u" valueReference="3" description="Input"
      causality="input" variability="continuous"><Real start="0"/></ScalarVariable>
    <!-- 4 --><ScalarVariable name="y" valueReference="4" description="Output, = x"
      causality="output" variability="continuous" initial="calculated"><Real/></ScalarVariable>
    <!-- 5 --><ScalarVariable name="x" valueReference="5" description="The state"
      causality="local" variability="continuous" initial="calculated"><Real/></ScalarVariable>
    <!-- 6 --><ScalarVariable name="der(x)" valueReference="6" description="(u - x)/tau"
      causality="local" variability="continuous" initial="calculated"><Real derivative="5"/></ScalarVariable>
    <!-- 7 --><ScalarVariable name="steps" valueReference="7" description="doStep calls made (0 in model exchange)"
      causality="output" variability="discrete" initial="calculated"><Integer/></ScalarVariable>
    <!-- 8 --><ScalarVariable name="positive" valueReference="8" description="y > 0"
      causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 9 --><ScalarVariable name="label" valueReference="9" description="Always lag"
      causality="output" variability="constant" initial="exact"><String start="lag"/></ScalarVariable>
    <!-- 10 --><ScalarVariable name="fail_at" valueReference="10"
      description="If >= 0: doStep / getDerivatives fail from this time on (-1: never)"
      causality="parameter" variability="fixed" initial="exact"><Real start="-1"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <!-- No output depends on the input u: y and positive follow the state x. -->
    <Outputs>
      <Unknown index="4" dependencies="5"/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies="5"/>
      <Unknown index="9" dependencies=""/>
    </Outputs>
    <Derivatives>
      <Unknown index="6" dependencies="3 5"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="4" dependencies="2"/>
      <Unknown index="5" dependencies="2"/>
      <Unknown index="6" dependencies="1 2 3"/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies="2"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
