<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="ExtremumSeeking" instantiationToken="{4a53e6d5-6a05-5dd1-993e-08a72366c49b}" description="Two-channel extremum seeking on the amplitude of an oscillating signal times a penalty on p1" generationTool="ramp-craft fmi3-export 0.1.0" generationDateAndTime="2026-12-12T00:00:00Z" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="ExtremumSeeking" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" hasEventMode="false" providesIntermediateUpdate="false" canReturnEarlyAfterIntermediateUpdate="false"/>
  <UnitDefinitions>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="rad/s"><BaseUnit s="-1" rad="1"/><DisplayUnit name="deg/s" factor="57.29577951308232"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/><DisplayUnit name="deg" factor="57.29577951308232"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Messages of calls that return fmi3Error"/>
    <Category name="logStatusFatal" description="Messages of calls that return fmi3Fatal"/>
    <Category name="logStatusWarning" description="Messages of calls that return fmi3Warning or fmi3Discard"/>
    <Category name="logEvents" description="Model events: initialization, termination requests"/>
    <Category name="logCalls" description="Every call into the FMU"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="6000.0" stepSize="0.1"/>
  <ModelVariables>
    <Float64 name="time" valueReference="1000000000" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="y" valueReference="0" description="measured oscillating signal (ramp pitch) whose amplitude is minimised" causality="input" variability="continuous" min="-1e100" max="1e100" start="0.0"/>
    <Float64 name="z1" valueReference="1" description="first penalised signal (e.g. a joint spring torque): J gains the factor 1 + (amplitude(z1) + amplitude(z2)) / z.reference" causality="input" variability="continuous" min="-1e100" max="1e100" start="0.0"/>
    <Float64 name="z2" valueReference="2" description="second penalised signal" causality="input" variability="continuous" min="-1e100" max="1e100" start="0.0"/>
    <Float64 name="p1.initial" valueReference="3" description="initial value of parameter 1 (ramp length)" causality="parameter" variability="fixed" initial="exact" unit="m" start="5.0"/>
    <Float64 name="p1.min" valueReference="4" description="lower bound of parameter 1 (ramp length)" causality="parameter" variability="fixed" initial="exact" unit="m" start="2.0"/>
    <Float64 name="p1.max" valueReference="5" description="upper bound of parameter 1 (ramp length)" causality="parameter" variability="fixed" initial="exact" unit="m" start="30.0"/>
    <Float64 name="p1.gain" valueReference="6" description="integrator gain: the estimate moves at -gain times the cost gradient" causality="parameter" variability="tunable" initial="exact" min="0.0" start="0.1"/>
    <Float64 name="p1.ditherAmplitude" valueReference="7" description="dither amplitude (mode 1)" causality="parameter" variability="fixed" initial="exact" min="0.0" unit="m" start="0.5"/>
    <Float64 name="p1.ditherFrequency" valueReference="8" description="dither (mode 1) or demodulation (mode 2) frequency" causality="parameter" variability="fixed" initial="exact" min="1e-9" unit="rad/s" start="0.031415926535897934"/>
    <Float64 name="p1.maxRate" valueReference="9" description="largest rate of the estimate of parameter 1 (ramp length) [its unit per s]" causality="parameter" variability="fixed" initial="exact" min="0.0" start="0.05"/>
    <Boolean name="p1.logScale" valueReference="10" description="seek on log10 of p1: initial, min, max, ditherAmplitude and maxRate in decades, p1 = 10^(estimate + dither), p1.estimate = 10^estimate" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="p1" valueReference="11" description="command for parameter 1 (ramp length): estimate plus dither, within bounds" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="p1.estimate" valueReference="12" description="current estimate of the optimal parameter 1 (ramp length)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="p1.gradient" valueReference="13" description="demodulated gradient estimate of the (log) cost" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="p2.initial" valueReference="14" description="initial value of parameter 2 (wave heading)" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" start="1.0471975511965976"/>
    <Float64 name="p2.min" valueReference="15" description="lower bound of parameter 2 (wave heading)" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" start="0.0"/>
    <Float64 name="p2.max" valueReference="16" description="upper bound of parameter 2 (wave heading)" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" start="1.5707963267948966"/>
    <Float64 name="p2.gain" valueReference="17" description="integrator gain: the estimate moves at -gain times the cost gradient" causality="parameter" variability="tunable" initial="exact" min="0.0" start="0.0003"/>
    <Float64 name="p2.ditherAmplitude" valueReference="18" description="dither amplitude (mode 1)" causality="parameter" variability="fixed" initial="exact" min="0.0" unit="rad" displayUnit="deg" start="0.05235987755982989"/>
    <Float64 name="p2.ditherFrequency" valueReference="19" description="dither (mode 1) or demodulation (mode 2) frequency" causality="parameter" variability="fixed" initial="exact" min="1e-9" unit="rad/s" start="0.012566370614359173"/>
    <Float64 name="p2.maxRate" valueReference="20" description="largest rate of the estimate of parameter 2 (wave heading) [its unit per s]" causality="parameter" variability="fixed" initial="exact" min="0.0" start="0.008726646259971648"/>
    <Boolean name="p2.logScale" valueReference="21" description="seek on log10 of p2: initial, min, max, ditherAmplitude and maxRate in decades, p2 = 10^(estimate + dither), p2.estimate = 10^estimate" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="p2" valueReference="22" description="command for parameter 2 (wave heading): estimate plus dither, within bounds" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="p2.estimate" valueReference="23" description="current estimate of the optimal parameter 2 (wave heading)" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="p2.gradient" valueReference="24" description="demodulated gradient estimate of the (log) cost" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="z.reference" valueReference="25" description="reference of the penalty on the amplitudes of z1 and z2 (0 = no such term)" causality="parameter" variability="fixed" initial="exact" min="0.0" start="0.0"/>
    <Float64 name="highpass.frequency" valueReference="26" description="high-pass corner on the cost" causality="parameter" variability="fixed" initial="exact" min="0.0" unit="rad/s" start="0.005"/>
    <Float64 name="lowpass.frequency" valueReference="27" description="low-pass corner on the demodulated signal (mode 1; mode 2 filters at each channel's own frequency)" causality="parameter" variability="fixed" initial="exact" min="1e-9" unit="rad/s" start="0.004"/>
    <Float64 name="amplitude.timeConstant" valueReference="28" description="time constant of the low-pass on y^2 in the amplitude detector" causality="parameter" variability="fixed" initial="exact" min="1e-6" unit="s" start="20.0"/>
    <Float64 name="penalty" valueReference="29" description="ramp penalty base P in J = amplitude * P^p1" causality="parameter" variability="fixed" initial="exact" min="1e-6" start="1.09"/>
    <Int32 name="mode" valueReference="30" description="1 = dithered ES (Ariyur &amp; Krstic), 2 = the paper's loop without dither" causality="parameter" variability="fixed" initial="exact" min="1" max="2" start="1"/>
    <Float64 name="start.delay" valueReference="31" description="hold the initial values this long while the cost settles" causality="parameter" variability="fixed" initial="exact" min="0.0" unit="s" start="200.0"/>
    <Boolean name="cost.log" valueReference="32" description="seek on ln J (same minimum, gains independent of the scale of y)" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Float64 name="response.lag" valueReference="33" description="time constant of the plant's response of the amplitude to p1; the penalty is delayed alike (0 = none)" causality="parameter" variability="fixed" initial="exact" min="0.0" unit="s" start="5.0"/>
    <Float64 name="solver.maxStep" valueReference="34" description="largest internal update interval" causality="parameter" variability="fixed" initial="exact" min="1e-6" unit="s" start="0.1"/>
    <Float64 name="cost" valueReference="35" description="J = amplitude * penalty^p1" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="amplitude" valueReference="36" description="sqrt(2 * lowpass(y^2))" causality="output" variability="continuous" initial="calculated"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="11"/>
    <Output valueReference="12"/>
    <Output valueReference="13"/>
    <Output valueReference="22"/>
    <Output valueReference="23"/>
    <Output valueReference="24"/>
    <Output valueReference="35"/>
    <Output valueReference="36"/>
    <InitialUnknown valueReference="11"/>
    <InitialUnknown valueReference="12"/>
    <InitialUnknown valueReference="13"/>
    <InitialUnknown valueReference="22"/>
    <InitialUnknown valueReference="23"/>
    <InitialUnknown valueReference="24"/>
    <InitialUnknown valueReference="35"/>
    <InitialUnknown valueReference="36"/>
  </ModelStructure>
</fmiModelDescription>
