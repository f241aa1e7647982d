<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="PdFinC" guid="{test-fmu-PdFinC}" description="A PD fin-torque controller on the vessels' relative heave (the controller template, in C)" generationTool="examples/controller/c/pd_fin.c" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="PdFinC" canHandleVariableCommunicationStepSize="true"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="N.s"><BaseUnit kg="1" m="1" s="-1"/></Unit>
    <Unit name="N.m"><BaseUnit kg="1" m="2" s="-2"/></Unit>
  </UnitDefinitions>
  <DefaultExperiment startTime="0" stopTime="600" stepSize="0.1"/>
  <ModelVariables>
    <!-- 1 --><ScalarVariable name="tcraft.heave" valueReference="0" description="T-Craft heave" causality="input" variability="continuous"><Real unit="m" start="0"/></ScalarVariable>
    <!-- 2 --><ScalarVariable name="tcraft.heaveRate" valueReference="1" description="T-Craft heave rate" causality="input" variability="continuous"><Real unit="m/s" start="0"/></ScalarVariable>
    <!-- 3 --><ScalarVariable name="seabase.heave" valueReference="2" description="Sea Base heave" causality="input" variability="continuous"><Real unit="m" start="0"/></ScalarVariable>
    <!-- 4 --><ScalarVariable name="seabase.heaveRate" valueReference="3" description="Sea Base heave rate" causality="input" variability="continuous"><Real unit="m/s" start="0"/></ScalarVariable>
    <!-- 5 --><ScalarVariable name="kp" valueReference="4" description="proportional gain" causality="parameter" variability="fixed" initial="exact"><Real unit="N" start="2e7"/></ScalarVariable>
    <!-- 6 --><ScalarVariable name="kd" valueReference="5" description="derivative gain" causality="parameter" variability="fixed" initial="exact"><Real unit="N.s" start="0"/></ScalarVariable>
    <!-- 7 --><ScalarVariable name="maxTorque" valueReference="6" description="saturation of the fin torque" causality="parameter" variability="fixed" initial="exact"><Real unit="N.m" start="6e7"/></ScalarVariable>
    <!-- 8 --><ScalarVariable name="fin.torque" valueReference="7" description="commanded fin torque" causality="output" variability="continuous" initial="calculated"><Real unit="N.m"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="8" dependencies="1 2 3 4"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="8" dependencies="1 2 3 4 5 6 7"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
