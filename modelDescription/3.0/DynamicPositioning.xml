<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="DynamicPositioning" instantiationToken="{807dcb7d-1d3b-533b-9a51-bd65714bc973}" description="Dynamic positioning of the T-Craft: a wave filter and a PID per axis (surge, sway, yaw) designed from a closed-loop bandwidth, saturated at the thrust limits with anti-windup" generationTool="ramp-craft fmi3-export 0.1.0" generationDateAndTime="2026-12-12T00:00:00Z" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="DynamicPositioning" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" hasEventMode="false" providesIntermediateUpdate="false" canReturnEarlyAfterIntermediateUpdate="false"/>
  <UnitDefinitions>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/><DisplayUnit name="deg" factor="57.29577951308232"/></Unit>
    <Unit name="rad/s"><BaseUnit s="-1" rad="1"/><DisplayUnit name="deg/s" factor="57.29577951308232"/></Unit>
    <Unit name="kg"><BaseUnit kg="1"/></Unit>
    <Unit name="kg.m2"><BaseUnit kg="1" m="2"/></Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="N.m"><BaseUnit kg="1" m="2" s="-2"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Messages of calls that return fmi3Error"/>
    <Category name="logStatusFatal" description="Messages of calls that return fmi3Fatal"/>
    <Category name="logStatusWarning" description="Messages of calls that return fmi3Warning or fmi3Discard"/>
    <Category name="logEvents" description="Model events: initialization, termination requests"/>
    <Category name="logCalls" description="Every call into the FMU"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="600.0" stepSize="0.1"/>
  <ModelVariables>
    <Float64 name="time" valueReference="1000000000" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="tcraft.surge" valueReference="0" description="the T-Craft's deviation from its station along world x (the plant's tcraft.surge)" causality="input" variability="continuous" min="-1000000.0" max="1000000.0" unit="m" start="0.0"/>
    <Float64 name="tcraft.sway" valueReference="1" description="the T-Craft's deviation from its station along world y (the plant's tcraft.sway)" causality="input" variability="continuous" min="-1000000.0" max="1000000.0" unit="m" start="0.0"/>
    <Float64 name="tcraft.yaw" valueReference="2" description="the T-Craft's yaw (the plant's tcraft.yaw); its station is yaw 0" causality="input" variability="continuous" min="-4.0" max="4.0" unit="rad" displayUnit="deg" start="0.0"/>
    <Boolean name="enabled" valueReference="3" description="thrust on; off, the thrust is 0 and the integrals are held at 0 while the filter follows the measurement" causality="input" variability="discrete" start="true"/>
    <Float64 name="dp.bandwidth" valueReference="4" description="closed-loop bandwidth: the frequency at which the loop's sensitivity on the design mass, wave filter included, is -3 dB" causality="parameter" variability="fixed" initial="exact" min="0.001" max="1.0" unit="rad/s" start="0.05"/>
    <Float64 name="dp.dampingRatio" valueReference="5" description="damping ratio of the PID's pole pair" causality="parameter" variability="fixed" initial="exact" min="0.3" max="2.0" start="0.7"/>
    <Float64 name="dp.integralRatio" valueReference="6" description="the PID's integral pole at this fraction of its natural frequency (0 = no integral action)" causality="parameter" variability="fixed" initial="exact" min="0.0" max="0.5" start="0.1"/>
    <Boolean name="dp.antiWindup" valueReference="7" description="stop the integral where it would drive a saturated thrust further out, and hold its term within the limit" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Float64 name="dp.mass.surge" valueReference="8" description="the T-Craft's mass with added mass in surge, for the design (default: the plant's T-Craft, hydro.model = 1)" causality="parameter" variability="fixed" initial="exact" min="1000.0" max="10000000000.0" unit="kg" start="2434420.1472667307"/>
    <Float64 name="dp.mass.sway" valueReference="9" description="the T-Craft's mass with added mass in sway, for the design" causality="parameter" variability="fixed" initial="exact" min="1000.0" max="10000000000.0" unit="kg" start="4636990.756698535"/>
    <Float64 name="dp.mass.yaw" valueReference="10" description="the T-Craft's yaw inertia with added inertia, for the design" causality="parameter" variability="fixed" initial="exact" min="1000.0" max="100000000000000.0" unit="kg.m2" start="646087378.7666626"/>
    <Float64 name="thrust.max.surge" valueReference="11" description="largest surge thrust" causality="parameter" variability="fixed" initial="exact" min="1.0" max="1000000000.0" unit="N" start="250000.0"/>
    <Float64 name="thrust.max.sway" valueReference="12" description="largest sway thrust" causality="parameter" variability="fixed" initial="exact" min="1.0" max="1000000000.0" unit="N" start="250000.0"/>
    <Float64 name="thrust.max.yaw" valueReference="13" description="largest yaw moment" causality="parameter" variability="fixed" initial="exact" min="1.0" max="100000000000.0" unit="N.m" start="5000000.0"/>
    <Float64 name="filter.frequency" valueReference="14" description="centre of the wave filter's notch: the wave peak (the plant's design sea: 0.714)" causality="parameter" variability="fixed" initial="exact" min="0.05" max="10.0" unit="rad/s" start="0.714"/>
    <Float64 name="filter.notchDepth" valueReference="15" description="the notch's gain at filter.frequency (1 = no notch)" causality="parameter" variability="fixed" initial="exact" min="0.001" max="1.0" start="0.1"/>
    <Float64 name="filter.notchWidth" valueReference="16" description="damping ratio of the notch's poles: its width" causality="parameter" variability="fixed" initial="exact" min="0.05" max="5.0" start="1.0"/>
    <Float64 name="filter.lowpassFrequency" valueReference="17" description="corner of the wave filter's second-order Butterworth low-pass" causality="parameter" variability="fixed" initial="exact" min="0.01" max="100.0" unit="rad/s" start="1.0"/>
    <Float64 name="dp.naturalFrequency" valueReference="18" description="natural frequency of the PID's pole pair that gives the loop dp.bandwidth" causality="calculatedParameter" variability="fixed" initial="calculated" unit="rad/s"/>
    <Float64 name="dp.surge.kp" valueReference="19" description="proportional gain in surge [N/m]" causality="calculatedParameter" variability="fixed" initial="calculated"/>
    <Float64 name="dp.surge.ki" valueReference="20" description="integral gain in surge [N/(m s)]" causality="calculatedParameter" variability="fixed" initial="calculated"/>
    <Float64 name="dp.surge.kd" valueReference="21" description="derivative gain in surge [N s/m]" causality="calculatedParameter" variability="fixed" initial="calculated"/>
    <Float64 name="dp.sway.kp" valueReference="22" description="proportional gain in sway [N/m]" causality="calculatedParameter" variability="fixed" initial="calculated"/>
    <Float64 name="dp.sway.ki" valueReference="23" description="integral gain in sway [N/(m s)]" causality="calculatedParameter" variability="fixed" initial="calculated"/>
    <Float64 name="dp.sway.kd" valueReference="24" description="derivative gain in sway [N s/m]" causality="calculatedParameter" variability="fixed" initial="calculated"/>
    <Float64 name="dp.yaw.kp" valueReference="25" description="proportional gain in yaw [N.m/rad]" causality="calculatedParameter" variability="fixed" initial="calculated"/>
    <Float64 name="dp.yaw.ki" valueReference="26" description="integral gain in yaw [N.m/(rad s)]" causality="calculatedParameter" variability="fixed" initial="calculated"/>
    <Float64 name="dp.yaw.kd" valueReference="27" description="derivative gain in yaw [N.m s/rad]" causality="calculatedParameter" variability="fixed" initial="calculated"/>
    <Float64 name="tcraft.thrust.surge" valueReference="28" description="thrust along the T-Craft's x axis, saturated at thrust.max.surge" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="tcraft.thrust.sway" valueReference="29" description="thrust along the T-Craft's y axis, saturated at thrust.max.sway" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="tcraft.thrust.yaw" valueReference="30" description="moment about the T-Craft's z axis, saturated at thrust.max.yaw" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="thrust.demand.surge" valueReference="31" description="the PID's surge thrust before saturation" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="thrust.demand.sway" valueReference="32" description="the PID's sway thrust before saturation" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="thrust.demand.yaw" valueReference="33" description="the PID's yaw moment before saturation" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Boolean name="thrust.saturated" valueReference="34" description="some axis's demand is beyond its limit" causality="output" variability="discrete" initial="calculated"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="28"/>
    <Output valueReference="29"/>
    <Output valueReference="30"/>
    <Output valueReference="31"/>
    <Output valueReference="32"/>
    <Output valueReference="33"/>
    <Output valueReference="34"/>
    <InitialUnknown valueReference="18"/>
    <InitialUnknown valueReference="19"/>
    <InitialUnknown valueReference="20"/>
    <InitialUnknown valueReference="21"/>
    <InitialUnknown valueReference="22"/>
    <InitialUnknown valueReference="23"/>
    <InitialUnknown valueReference="24"/>
    <InitialUnknown valueReference="25"/>
    <InitialUnknown valueReference="26"/>
    <InitialUnknown valueReference="27"/>
    <InitialUnknown valueReference="28"/>
    <InitialUnknown valueReference="29"/>
    <InitialUnknown valueReference="30"/>
    <InitialUnknown valueReference="31"/>
    <InitialUnknown valueReference="32"/>
    <InitialUnknown valueReference="33"/>
    <InitialUnknown valueReference="34"/>
  </ModelStructure>
</fmiModelDescription>
