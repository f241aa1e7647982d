<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="MeVanDerPol" guid="{test-fmu-MeVanDerPol}" description="The van der Pol oscillator, stiff for large mu (tests/fmus/me2.c)" generationTool="tests/fmus/me2.c" variableNamingConvention="structured" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="MeVanDerPol"/>
  <LogCategories>
    <Category name="logEvents"/>
    <Category name="logStatusError"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="20"/>
  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="x0" valueReference="0" causality="output" variability="continuous" initial="exact"><Real start="2"/></ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="x1" valueReference="1" causality="output" variability="continuous" initial="exact"><Real start="0"/></ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="der(x0)" valueReference="2" causality="local" variability="continuous" initial="calculated"><Real derivative="1"/></ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="der(x1)" valueReference="3" causality="local" variability="continuous" initial="calculated"><Real derivative="2"/></ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="mu" valueReference="4" causality="parameter" variability="fixed" initial="exact"><Real start="1"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="1"/>
      <Unknown index="2"/>
    </Outputs>
    <Derivatives>
      <Unknown index="3" dependencies="2"/>
      <Unknown index="4" dependencies="1 2"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="3"/>
      <Unknown index="4"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
