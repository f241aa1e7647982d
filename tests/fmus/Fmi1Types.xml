<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="1.0" modelName="Fmi1Types" modelIdentifier="Fmi1Types" guid="{test-fmu-Fmi1Types}" description="An FMI 1.0 Co-Simulation slave: a gain, an integrator and one variable of each type (tests/fmus/fmi1.c)" generationTool="tests/fmus/fmi1.c" numberOfContinuousStates="1" numberOfEventIndicators="0" variableNamingConvention="structured">
  <UnitDefinitions>
    <BaseUnit unit="rad">
      <DisplayUnitDefinition displayUnit="deg" gain="57.29577951308232"/>
    </BaseUnit>
  </UnitDefinitions>
  <TypeDefinitions>
    <Type name="Angle">
      <RealType quantity="Angle" unit="rad" displayUnit="deg"/>
    </Type>
  </TypeDefinitions>
  <DefaultExperiment startTime="0" stopTime="1" tolerance="1e-6"/>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" description="input" causality="input">
      <Real declaredType="Angle" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="k" valueReference="1" description="gain" variability="parameter">
      <Real start="2"/>
    </ScalarVariable>
    <ScalarVariable name="y" valueReference="2" description="k u" causality="output">
      <Real declaredType="Angle"/>
      <DirectDependency><Name>u</Name></DirectDependency>
    </ScalarVariable>
    <ScalarVariable name="x" valueReference="3" description="x0 + integral of u" causality="output">
      <Real/>
      <DirectDependency/>
    </ScalarVariable>
    <ScalarVariable name="x0" valueReference="4" description="start of x" variability="parameter">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="gain.y" valueReference="2" description="y by another name" causality="output" alias="alias">
      <Real declaredType="Angle"/>
    </ScalarVariable>
    <ScalarVariable name="minus_y" valueReference="2" description="-y" causality="output" alias="negatedAlias">
      <Real declaredType="Angle"/>
    </ScalarVariable>
    <ScalarVariable name="n_in" valueReference="5" causality="input" variability="discrete">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="n_out" valueReference="6" description="n_in + 1" causality="output" variability="discrete">
      <Integer/>
      <DirectDependency/>
    </ScalarVariable>
    <ScalarVariable name="b_in" valueReference="7" causality="input" variability="discrete">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="b_out" valueReference="8" description="not b_in" causality="output" variability="discrete">
      <Boolean/>
      <DirectDependency/>
    </ScalarVariable>
    <ScalarVariable name="label" valueReference="9" variability="parameter">
      <String start="fmi1"/>
    </ScalarVariable>
    <ScalarVariable name="label_out" valueReference="10" causality="output" variability="discrete">
      <String/>
      <DirectDependency/>
    </ScalarVariable>
    <ScalarVariable name="counter" valueReference="11" description="steps taken" causality="output" variability="discrete">
      <Integer/>
      <DirectDependency/>
    </ScalarVariable>
  </ModelVariables>
  <Implementation>
    <CoSimulation_StandAlone>
      <Capabilities canHandleVariableCommunicationStepSize="true" canHandleEvents="false" canRejectSteps="false" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="false"/>
    </CoSimulation_StandAlone>
  </Implementation>
</fmiModelDescription>
