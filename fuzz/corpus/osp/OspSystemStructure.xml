<OspSystemStructure xmlns="http://opensimulationplatform.com/MSMI/OSPSystemStructure" version="0.1">
  <BaseStepSize>0.25</BaseStepSize>
  <Simulators>
    <Simulator name="a" source="a.fmu"><InitialValues><InitialValue variable="u"><Real value="2"/></InitialValue></InitialValues></Simulator>
    <Simulator name="b" source="b.fmu"/>
  </Simulators>
  <Functions><LinearTransformation name="f" factor="0.5" offset="1.25"/></Functions>
  <Connections>
    <VariableConnection><Variable simulator="b" name="u"/><Variable simulator="a" name="y"/></VariableConnection>
    <SignalConnection><Variable simulator="b" name="y"/><Signal function="f" name="in"/></SignalConnection>
    <SignalConnection><Signal function="f" name="out"/><Variable simulator="a" name="u"/></SignalConnection>
  </Connections>
</OspSystemStructure>
