<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="DynamicPositioning" guid="{807dcb7d-1d3b-533b-9a51-bd65714bc973}" description="Dynamic positioning of the T-Craft: a wave filter and a PID per axis (surge, sway, yaw) designed from a closed-loop bandwidth, saturated at the thrust limits with anti-windup" generationTool="ramp-craft fmi2-export 0.1.0" generationDateAndTime="2026-12-12T00:00:00Z" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="DynamicPositioning" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Messages of calls that return fmi2Error"/>
    <Category name="logStatusFatal" description="Messages of calls that return fmi2Fatal"/>
    <Category name="logStatusWarning" description="Messages of calls that return fmi2Warning or fmi2Discard"/>
    <Category name="logEvents" description="Model events: initialization, termination requests"/>
    <Category name="logCalls" description="Every call into the FMU"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="600.0" stepSize="0.1"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="tcraft.surge" valueReference="0" description="the T-Craft's deviation from its station along world x (the plant's tcraft.surge)" causality="input" variability="continuous">
      <Real unit="m" min="-1000000.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="tcraft.sway" valueReference="1" description="the T-Craft's deviation from its station along world y (the plant's tcraft.sway)" causality="input" variability="continuous">
      <Real unit="m" min="-1000000.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="tcraft.yaw" valueReference="2" description="the T-Craft's yaw (the plant's tcraft.yaw); its station is yaw 0" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" min="-4.0" max="4.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="enabled" valueReference="3" description="thrust on; off, the thrust is 0 and the integrals are held at 0 while the filter follows the measurement" causality="input" variability="discrete">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="dp.bandwidth" valueReference="4" description="closed-loop bandwidth: the frequency at which the loop's sensitivity on the design mass, wave filter included, is -3 dB" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.001" max="1.0" start="0.05"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="dp.dampingRatio" valueReference="5" description="damping ratio of the PID's pole pair" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.3" max="2.0" start="0.7"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="dp.integralRatio" valueReference="6" description="the PID's integral pole at this fraction of its natural frequency (0 = no integral action)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="0.5" start="0.1"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="dp.antiWindup" valueReference="7" description="stop the integral where it would drive a saturated thrust further out, and hold its term within the limit" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="dp.mass.surge" valueReference="8" description="the T-Craft's mass with added mass in surge, for the design (default: the plant's T-Craft, hydro.model = 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="1000.0" max="10000000000.0" start="2434420.1472667307"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="dp.mass.sway" valueReference="9" description="the T-Craft's mass with added mass in sway, for the design" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="1000.0" max="10000000000.0" start="4636990.756698535"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="dp.mass.yaw" valueReference="10" description="the T-Craft's yaw inertia with added inertia, for the design" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="1000.0" max="100000000000000.0" start="646087378.7666626"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="thrust.max.surge" valueReference="11" description="largest surge thrust" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" min="1.0" max="1000000000.0" start="250000.0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="thrust.max.sway" valueReference="12" description="largest sway thrust" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" min="1.0" max="1000000000.0" start="250000.0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="thrust.max.yaw" valueReference="13" description="largest yaw moment" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="1.0" max="100000000000.0" start="5000000.0"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="filter.frequency" valueReference="14" description="centre of the wave filter's notch: the wave peak (the plant's design sea: 0.714)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.05" max="10.0" start="0.714"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="filter.notchDepth" valueReference="15" description="the notch's gain at filter.frequency (1 = no notch)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.001" max="1.0" start="0.1"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="filter.notchWidth" valueReference="16" description="damping ratio of the notch's poles: its width" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.05" max="5.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="filter.lowpassFrequency" valueReference="17" description="corner of the wave filter's second-order Butterworth low-pass" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.01" max="100.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="dp.naturalFrequency" valueReference="18" description="natural frequency of the PID's pole pair that gives the loop dp.bandwidth" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="dp.surge.kp" valueReference="19" description="proportional gain in surge [N/m]" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="dp.surge.ki" valueReference="20" description="integral gain in surge [N/(m s)]" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="dp.surge.kd" valueReference="21" description="derivative gain in surge [N s/m]" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="dp.sway.kp" valueReference="22" description="proportional gain in sway [N/m]" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="dp.sway.ki" valueReference="23" description="integral gain in sway [N/(m s)]" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="dp.sway.kd" valueReference="24" description="derivative gain in sway [N s/m]" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="dp.yaw.kp" valueReference="25" description="proportional gain in yaw [N.m/rad]" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="dp.yaw.ki" valueReference="26" description="integral gain in yaw [N.m/(rad s)]" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="dp.yaw.kd" valueReference="27" description="derivative gain in yaw [N.m s/rad]" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="tcraft.thrust.surge" valueReference="28" description="thrust along the T-Craft's x axis, saturated at thrust.max.surge" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="tcraft.thrust.sway" valueReference="29" description="thrust along the T-Craft's y axis, saturated at thrust.max.sway" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="tcraft.thrust.yaw" valueReference="30" description="moment about the T-Craft's z axis, saturated at thrust.max.yaw" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="thrust.demand.surge" valueReference="31" description="the PID's surge thrust before saturation" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="thrust.demand.sway" valueReference="32" description="the PID's sway thrust before saturation" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="thrust.demand.yaw" valueReference="33" description="the PID's yaw moment before saturation" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="thrust.saturated" valueReference="34" description="some axis's demand is beyond its limit" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="29"/>
      <Unknown index="30"/>
      <Unknown index="31"/>
      <Unknown index="32"/>
      <Unknown index="33"/>
      <Unknown index="34"/>
      <Unknown index="35"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="19"/>
      <Unknown index="20"/>
      <Unknown index="21"/>
      <Unknown index="22"/>
      <Unknown index="23"/>
      <Unknown index="24"/>
      <Unknown index="25"/>
      <Unknown index="26"/>
      <Unknown index="27"/>
      <Unknown index="28"/>
      <Unknown index="29"/>
      <Unknown index="30"/>
      <Unknown index="31"/>
      <Unknown index="32"/>
      <Unknown index="33"/>
      <Unknown index="34"/>
      <Unknown index="35"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
