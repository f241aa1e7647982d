<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="MeBall" guid="{test-fmu-MeBall}" description="A bouncing ball: a state event at each impact (tests/fmus/me2.c)" generationTool="tests/fmus/me2.c" variableNamingConvention="structured" numberOfEventIndicators="1">
  <ModelExchange modelIdentifier="MeBall"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents"/>
    <Category name="logStatusError"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="3" tolerance="1e-8"/>
  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="h" valueReference="0" description="height" causality="output" variability="continuous" initial="exact"><Real unit="m" start="1"/></ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="v" valueReference="1" description="velocity" causality="output" variability="continuous" initial="exact"><Real unit="m/s" start="0"/></ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="der(h)" valueReference="2" causality="local" variability="continuous" initial="calculated"><Real unit="m/s" derivative="1"/></ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="der(v)" valueReference="3" causality="local" variability="continuous" initial="calculated"><Real unit="m/s2" derivative="2"/></ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="g" valueReference="4" description="gravity" causality="parameter" variability="fixed" initial="exact"><Real unit="m/s2" start="9.81"/></ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="e" valueReference="5" description="coefficient of restitution" causality="parameter" variability="tunable" initial="exact"><Real start="0.7" min="0" max="1"/></ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="vMin" valueReference="6" description="slowest rebound: the ball rests below it" causality="parameter" variability="fixed" initial="exact"><Real unit="m/s" start="0.1"/></ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="lastBounce" valueReference="7" description="time of the last impact (-1: none yet)" causality="output" variability="discrete" initial="calculated"><Real unit="s"/></ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="bounces" valueReference="0" description="impacts so far" causality="output" variability="discrete" initial="calculated"><Integer/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="1"/>
      <Unknown index="2"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
    </Outputs>
    <Derivatives>
      <Unknown index="3" dependencies="2"/>
      <Unknown index="4" dependencies=""/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="3"/>
      <Unknown index="4"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
