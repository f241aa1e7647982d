<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="MeStair" guid="{test-fmu-MeStair}" description="A counter raised by time events at t = 1, 2, 3, ... (tests/fmus/me2.c)" generationTool="tests/fmus/me2.c" variableNamingConvention="structured" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="MeStair"/>
  <UnitDefinitions>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents"/>
    <Category name="logStatusError"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10"/>
  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="tStop" valueReference="0" description="the FMU ends the run here (terminateSimulation)" causality="parameter" variability="fixed" initial="exact"><Real unit="s" start="1e300"/></ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="counter" valueReference="0" description="time events so far" causality="output" variability="discrete" initial="calculated"><Integer/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="2"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="2"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
