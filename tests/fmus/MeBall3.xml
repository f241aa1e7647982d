<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="MeBall3" instantiationToken="{test-fmu-MeBall3}" generationTool="tests/fmus/me3.c" description="A bouncing ball in FMI 3.0 Model Exchange: a state event at each impact (tests/fmus/me3.c)">
  <ModelExchange modelIdentifier="MeBall3"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="3" tolerance="1e-8"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="h" valueReference="1" description="height" causality="output" variability="continuous" initial="exact" unit="m" start="1"/>
    <Float64 name="der(h)" valueReference="2" causality="local" variability="continuous" initial="calculated" unit="m/s" derivative="1"/>
    <Float64 name="v" valueReference="3" description="velocity" causality="output" variability="continuous" initial="exact" unit="m/s" start="0"/>
    <Float64 name="der(v)" valueReference="4" causality="local" variability="continuous" initial="calculated" unit="m/s2" derivative="3"/>
    <Float64 name="g" valueReference="5" causality="parameter" variability="fixed" initial="exact" unit="m/s2" start="9.81"/>
    <Float64 name="e" valueReference="6" causality="parameter" variability="tunable" initial="exact" min="0" max="1" start="0.7"/>
    <Float64 name="vMin" valueReference="7" causality="parameter" variability="fixed" initial="exact" unit="m/s" start="0.1"/>
    <Float64 name="lastBounce" valueReference="8" description="time of the last impact (-1: none yet)" causality="output" variability="discrete" initial="calculated" unit="s"/>
    <Int32 name="bounces" valueReference="9" description="impacts so far" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="z" valueReference="10" description="the event indicator: h in flight" causality="local" variability="continuous" initial="calculated"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="1"/>
    <Output valueReference="3"/>
    <Output valueReference="8"/>
    <Output valueReference="9"/>
    <ContinuousStateDerivative valueReference="2"/>
    <ContinuousStateDerivative valueReference="4"/>
    <InitialUnknown valueReference="2"/>
    <InitialUnknown valueReference="4"/>
    <InitialUnknown valueReference="8"/>
    <InitialUnknown valueReference="9"/>
    <EventIndicator valueReference="10"/>
  </ModelStructure>
</fmiModelDescription>
