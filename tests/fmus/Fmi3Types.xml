<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Fmi3Types" instantiationToken="{test-fmu-Fmi3Types}" generationTool="tests/fmus/fmi3.c" description="One input and one output of each FMI 3.0 scalar type (tests/fmus/fmi3.c)">
  <CoSimulation modelIdentifier="Fmi3Types" canHandleVariableCommunicationStepSize="true" providesIntermediateUpdate="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false"/>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <Float64 name="u" valueReference="1" causality="input" variability="continuous" start="0">
      <Alias name="gain.u" description="u under its block's name"/>
    </Float64>
    <Float64 name="y" valueReference="2" causality="output" variability="continuous"/>
    <Float64 name="k" valueReference="3" causality="parameter" variability="fixed" start="2"/>
    <Float64 name="x" valueReference="4" causality="output" variability="continuous"/>
    <Float32 name="f32_in" valueReference="5" causality="input" variability="continuous" start="0"/>
    <Float32 name="f32_out" valueReference="6" causality="output" variability="continuous"/>
    <Int8 name="i8_in" valueReference="7" causality="input" variability="discrete" start="0"/>
    <Int8 name="i8_out" valueReference="8" causality="output" variability="discrete"/>
    <UInt16 name="u16_in" valueReference="9" causality="input" variability="discrete" start="0"/>
    <UInt16 name="u16_out" valueReference="10" causality="output" variability="discrete"/>
    <Int32 name="i32_in" valueReference="11" causality="input" variability="discrete" start="0"/>
    <Int32 name="i32_out" valueReference="12" causality="output" variability="discrete"/>
    <Int64 name="i64_in" valueReference="13" causality="input" variability="discrete" start="0"/>
    <Int64 name="i64_out" valueReference="14" causality="output" variability="discrete"/>
    <UInt64 name="u64_in" valueReference="15" causality="input" variability="discrete" start="0"/>
    <UInt64 name="u64_out" valueReference="16" causality="output" variability="discrete"/>
    <Boolean name="b_in" valueReference="17" causality="input" variability="discrete" start="false"/>
    <Boolean name="b_out" valueReference="18" causality="output" variability="discrete"/>
    <String name="label" valueReference="19" causality="parameter" variability="fixed">
      <Start value="fmi3"/>
      <Alias name="tag"/>
    </String>
    <String name="label_out" valueReference="20" causality="output" variability="discrete"/>
    <Int32 name="counter" valueReference="21" causality="output" variability="discrete"/>
    <Float64 name="vec" valueReference="22" causality="output" variability="continuous">
      <Dimension start="3"/>
    </Float64>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="2"/>
    <Output valueReference="4"/>
    <Output valueReference="6"/>
    <Output valueReference="8"/>
    <Output valueReference="10"/>
    <Output valueReference="12"/>
    <Output valueReference="14"/>
    <Output valueReference="16"/>
    <Output valueReference="18"/>
    <Output valueReference="20"/>
    <Output valueReference="21"/>
    <Output valueReference="22"/>
    <InitialUnknown valueReference="2"/>
    <InitialUnknown valueReference="4"/>
    <InitialUnknown valueReference="6"/>
    <InitialUnknown valueReference="8"/>
    <InitialUnknown valueReference="10"/>
    <InitialUnknown valueReference="12"/>
    <InitialUnknown valueReference="14"/>
    <InitialUnknown valueReference="16"/>
    <InitialUnknown valueReference="18"/>
    <InitialUnknown valueReference="20"/>
    <InitialUnknown valueReference="21"/>
    <InitialUnknown valueReference="22"/>
  </ModelStructure>
</fmiModelDescription>
