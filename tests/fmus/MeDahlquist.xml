<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="MeDahlquist" guid="{test-fmu-MeDahlquist}" description="The Dahlquist test equation x' = -k x (tests/fmus/me2.c)" generationTool="tests/fmus/me2.c" variableNamingConvention="structured" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="MeDahlquist"/>
  <CoSimulation modelIdentifier="MeDahlquist" canHandleVariableCommunicationStepSize="true"/>
  <LogCategories>
    <Category name="logEvents"/>
    <Category name="logStatusError"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10"/>
  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="x" valueReference="0" causality="output" variability="continuous" initial="exact"><Real start="1"/></ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="der(x)" valueReference="1" causality="local" variability="continuous" initial="calculated"><Real derivative="1"/></ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="k" valueReference="2" causality="parameter" variability="fixed" initial="exact"><Real start="1"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="1"/>
    </Outputs>
    <Derivatives>
      <Unknown index="2" dependencies="1"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="2"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
