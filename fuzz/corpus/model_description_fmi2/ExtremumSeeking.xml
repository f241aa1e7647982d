<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="ExtremumSeeking" guid="{4a53e6d5-6a05-5dd1-993e-08a72366c49b}" description="Two-channel extremum seeking on the amplitude of an oscillating signal times a penalty on p1" generationTool="ramp-craft fmi2-export 0.1.0" generationDateAndTime="2026-12-12T00:00:00Z" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="ExtremumSeeking" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Messages of calls that return fmi2Error"/>
    <Category name="logStatusFatal" description="Messages of calls that return fmi2Fatal"/>
    <Category name="logStatusWarning" description="Messages of calls that return fmi2Warning or fmi2Discard"/>
    <Category name="logEvents" description="Model events: initialization, termination requests"/>
    <Category name="logCalls" description="Every call into the FMU"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="6000.0" stepSize="0.1"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="y" valueReference="0" description="measured oscillating signal (ramp pitch) whose amplitude is minimised" causality="input" variability="continuous">
      <Real min="-1e100" max="1e100" start="0.0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="z1" valueReference="1" description="first penalised signal (e.g. a joint spring torque): J gains the factor 1 + (amplitude(z1) + amplitude(z2)) / z.reference" causality="input" variability="continuous">
      <Real min="-1e100" max="1e100" start="0.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="z2" valueReference="2" description="second penalised signal" causality="input" variability="continuous">
      <Real min="-1e100" max="1e100" start="0.0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="p1.initial" valueReference="3" description="initial value of parameter 1 (ramp length)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="5.0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="p1.min" valueReference="4" description="lower bound of parameter 1 (ramp length)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="2.0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="p1.max" valueReference="5" description="upper bound of parameter 1 (ramp length)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="30.0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="p1.gain" valueReference="6" description="integrator gain: the estimate moves at -gain times the cost gradient" causality="parameter" variability="tunable" initial="exact">
      <Real min="0.0" start="0.1"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="p1.ditherAmplitude" valueReference="7" description="dither amplitude (mode 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0" start="0.5"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="p1.ditherFrequency" valueReference="8" description="dither (mode 1) or demodulation (mode 2) frequency" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="1e-9" start="0.031415926535897934"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="p1.maxRate" valueReference="9" description="largest rate of the estimate of parameter 1 (ramp length) [its unit per s]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="0.05"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="p1.logScale" valueReference="10" description="seek on log10 of p1: initial, min, max, ditherAmplitude and maxRate in decades, p1 = 10^(estimate + dither), p1.estimate = 10^estimate" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="p1" valueReference="11" description="command for parameter 1 (ramp length): estimate plus dither, within bounds" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="p1.estimate" valueReference="12" description="current estimate of the optimal parameter 1 (ramp length)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="p1.gradient" valueReference="13" description="demodulated gradient estimate of the (log) cost" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="p2.initial" valueReference="14" description="initial value of parameter 2 (wave heading)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="1.0471975511965976"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="p2.min" valueReference="15" description="lower bound of parameter 2 (wave heading)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="p2.max" valueReference="16" description="upper bound of parameter 2 (wave heading)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="1.5707963267948966"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="p2.gain" valueReference="17" description="integrator gain: the estimate moves at -gain times the cost gradient" causality="parameter" variability="tunable" initial="exact">
      <Real min="0.0" start="0.0003"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="p2.ditherAmplitude" valueReference="18" description="dither amplitude (mode 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0.0" start="0.05235987755982989"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="p2.ditherFrequency" valueReference="19" description="dither (mode 1) or demodulation (mode 2) frequency" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="1e-9" start="0.012566370614359173"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="p2.maxRate" valueReference="20" description="largest rate of the estimate of parameter 2 (wave heading) [its unit per s]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="0.008726646259971648"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="p2.logScale" valueReference="21" description="seek on log10 of p2: initial, min, max, ditherAmplitude and maxRate in decades, p2 = 10^(estimate + dither), p2.estimate = 10^estimate" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="p2" valueReference="22" description="command for parameter 2 (wave heading): estimate plus dither, within bounds" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="p2.estimate" valueReference="23" description="current estimate of the optimal parameter 2 (wave heading)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="p2.gradient" valueReference="24" description="demodulated gradient estimate of the (log) cost" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="z.reference" valueReference="25" description="reference of the penalty on the amplitudes of z1 and z2 (0 = no such term)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="highpass.frequency" valueReference="26" description="high-pass corner on the cost" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="0.005"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="lowpass.frequency" valueReference="27" description="low-pass corner on the demodulated signal (mode 1; mode 2 filters at each channel's own frequency)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="1e-9" start="0.004"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="amplitude.timeConstant" valueReference="28" description="time constant of the low-pass on y^2 in the amplitude detector" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="1e-6" start="20.0"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="penalty" valueReference="29" description="ramp penalty base P in J = amplitude * P^p1" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-6" start="1.09"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="mode" valueReference="30" description="1 = dithered ES (Ariyur &amp; Krstic), 2 = the paper's loop without dither" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2" start="1"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="start.delay" valueReference="31" description="hold the initial values this long while the cost settles" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="200.0"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="cost.log" valueReference="32" description="seek on ln J (same minimum, gains independent of the scale of y)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="response.lag" valueReference="33" description="time constant of the plant's response of the amplitude to p1; the penalty is delayed alike (0 = none)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="5.0"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="solver.maxStep" valueReference="34" description="largest internal update interval" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="1e-6" start="0.1"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="cost" valueReference="35" description="J = amplitude * penalty^p1" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="amplitude" valueReference="36" description="sqrt(2 * lowpass(y^2))" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="23"/>
      <Unknown index="24"/>
      <Unknown index="25"/>
      <Unknown index="36"/>
      <Unknown index="37"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="23"/>
      <Unknown index="24"/>
      <Unknown index="25"/>
      <Unknown index="36"/>
      <Unknown index="37"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
