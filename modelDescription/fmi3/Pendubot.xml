<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Pendubot" instantiationToken="{2c42e8e0-9a8d-5619-a468-4abf9f6a8634}" description="Pendubot (two-link arm, torque on joint 1) balanced around upright, eq. 21 of the ADHDP(lambda) paper; trials restart from a seeded random state after leaving the failure box" author="pendubot-adhdp" version="0.1.0" license="MIT OR Apache-2.0" generationTool="fmi-layer 0.1.0" variableNamingConvention="flat">
  <ModelExchange modelIdentifier="Pendubot" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" needsCompletedIntegratorStep="false"/>
  <CoSimulation modelIdentifier="Pendubot" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" hasEventMode="false"/>
  <UnitDefinitions>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
      <DisplayUnit name="deg/s2" factor="57.29577951308232"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="kg.m">
      <BaseUnit kg="1" m="1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
      <DisplayUnit name="ms" factor="1000"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <Float64Type name="N.m" unit="N.m"/>
    <Float64Type name="rad, shown in deg" unit="rad" displayUnit="deg"/>
    <Float64Type name="rad/s, shown in deg/s" unit="rad/s" displayUnit="deg/s"/>
    <Float64Type name="kg.m2" unit="kg.m2"/>
    <Float64Type name="kg.m" unit="kg.m"/>
    <Float64Type name="m/s2" unit="m/s2"/>
    <Float64Type name="s, shown in ms" unit="s" displayUnit="ms"/>
    <Float64Type name="rad/s" unit="rad/s"/>
    <Float64Type name="rad/s2" unit="rad/s2"/>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Initialization, trial starts and ends, termination, saved and restored states"/>
    <Category name="logStatusWarning" description="Messages of calls that return a Warning status"/>
    <Category name="logStatusDiscard" description="Messages of calls that return a Discard status"/>
    <Category name="logStatusError" description="Messages of calls that return an Error status: what was wrong and how to fix it"/>
    <Category name="logStatusFatal" description="Messages of calls that return a Fatal status"/>
    <Category name="logAll" description="Every category above and the model's own"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="60" stepSize="0.01"/>
  <ModelVariables>
    <Float64 name="time" valueReference="65535" description="Simulation time" causality="independent" variability="continuous"/>
    <Float64 name="tau" valueReference="0" description="Torque on joint 1, held constant over the step" causality="input" variability="continuous" declaredType="N.m" start="0"/>
    <Float64 name="q1" valueReference="1" description="Angle of link 1 from upright" causality="output" variability="continuous" initial="calculated" declaredType="rad, shown in deg" reinit="true"/>
    <Float64 name="dq1" valueReference="2" description="Angular velocity of link 1" causality="output" variability="continuous" initial="calculated" declaredType="rad/s, shown in deg/s" reinit="true"/>
    <Float64 name="q2" valueReference="3" description="Angle of link 2 relative to link 1" causality="output" variability="continuous" initial="calculated" declaredType="rad, shown in deg" reinit="true"/>
    <Float64 name="dq2" valueReference="4" description="Angular velocity of link 2 relative to link 1" causality="output" variability="continuous" initial="calculated" declaredType="rad/s, shown in deg/s" reinit="true"/>
    <Float64 name="r" valueReference="5" description="Reward (eq. 22): 0 inside the failure box, -1 outside" causality="output" variability="discrete" initial="calculated" min="-1" max="0"/>
    <Boolean name="failed" valueReference="6" description="The state is outside the failure box: the trial has failed" causality="output" variability="discrete" initial="calculated"/>
    <Int32 name="trial" valueReference="7" description="Trial number, 1 for the first" causality="output" variability="discrete" initial="calculated" min="1"/>
    <Int32 name="trial_steps" valueReference="8" description="Steps taken in the current trial, the failing step included (Co-Simulation; 0 under Model Exchange)" causality="output" variability="discrete" initial="calculated" min="0"/>
    <Boolean name="restart" valueReference="9" description="While true, each step starts the next trial from the seeded start stream instead of integrating, as the step after a failure does; set it for one step to end a trial early" causality="input" variability="discrete" start="false"/>
    <Float64 name="theta1" valueReference="10" description="theta1 = m1 lc1^2 + m2 l1^2 + I1 (eq. 21); &gt; 0, and theta1 theta2 &gt; theta3^2" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m2" start="0.0308"/>
    <Float64 name="theta2" valueReference="11" description="theta2 = m2 lc2^2 + I2 (eq. 21; printed 0.0306, the lab pendubot has 0.0106); &gt; 0, and theta1 theta2 &gt; theta3^2" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m2" start="0.0306"/>
    <Float64 name="theta3" valueReference="12" description="theta3 = m2 l1 lc2 (eq. 21); theta1 theta2 &gt; theta3^2" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m2" min="0" start="0.0095"/>
    <Float64 name="theta4" valueReference="13" description="theta4 = m1 lc1 + m2 l1 (eq. 21)" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m" min="0" start="0.2087"/>
    <Float64 name="theta5" valueReference="14" description="theta5 = m2 lc2 (eq. 21)" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m" min="0" start="0.063"/>
    <Float64 name="g" valueReference="15" description="Gravitational acceleration" causality="parameter" variability="fixed" initial="exact" declaredType="m/s2" min="0" start="9.81"/>
    <Float64 name="q1_0" valueReference="16" description="Centre of q1 at each trial start" causality="parameter" variability="fixed" initial="exact" declaredType="rad, shown in deg" start="0"/>
    <Float64 name="dq1_0" valueReference="17" description="Centre of dq1 at each trial start" causality="parameter" variability="fixed" initial="exact" declaredType="rad/s, shown in deg/s" start="0"/>
    <Float64 name="q2_0" valueReference="18" description="Centre of q2 at each trial start" causality="parameter" variability="fixed" initial="exact" declaredType="rad, shown in deg" start="0"/>
    <Float64 name="dq2_0" valueReference="19" description="Centre of dq2 at each trial start" causality="parameter" variability="fixed" initial="exact" declaredType="rad/s, shown in deg/s" start="0"/>
    <Float64 name="q_spread" valueReference="20" description="Half-width of the uniform random offset added to q1 and q2 at each trial start" causality="parameter" variability="fixed" initial="exact" declaredType="rad, shown in deg" min="0" start="0.017453292519943295"/>
    <Float64 name="dq_spread" valueReference="21" description="Half-width of the uniform random offset added to dq1 and dq2 at each trial start" causality="parameter" variability="fixed" initial="exact" declaredType="rad/s, shown in deg/s" min="0" start="0"/>
    <Float64 name="q1_max" valueReference="22" description="Failure bound: a trial fails when |q1| &gt;= q1_max; &gt; 0" causality="parameter" variability="fixed" initial="exact" declaredType="rad, shown in deg" start="0.6981317007977318"/>
    <Float64 name="q2_max" valueReference="23" description="Failure bound: a trial fails when |q2| &gt;= q2_max; &gt; 0" causality="parameter" variability="fixed" initial="exact" declaredType="rad, shown in deg" start="0.20943951023931956"/>
    <Float64 name="max_step" valueReference="24" description="Longest RK4 substep inside one communication step; &gt; 0 (a step of h seconds takes ceil(h / max_step) substeps, at most max_substeps)" causality="parameter" variability="fixed" initial="exact" declaredType="s, shown in ms" start="0.0025"/>
    <Boolean name="reset_on_failure" valueReference="25" description="After a failed step, the next step starts a new trial from a fresh random state instead of integrating" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Int32 name="seed" valueReference="26" description="Seed of the trial-start random stream (ChaCha8)" causality="parameter" variability="fixed" initial="exact" min="0" start="0"/>
    <Int32 name="max_substeps" valueReference="27" description="Most integrator substeps one doStep may take (a step of h seconds takes ceil(h / max_step) substeps, at most max_substeps); a longer step is refused with an Error status and no effect" causality="parameter" variability="tunable" initial="exact" min="1" max="1000000000" start="10000000"/>
    <Float64 name="der(q1)" valueReference="28" description="Time derivative of q1: angle of link 1 from upright" causality="local" variability="continuous" initial="calculated" declaredType="rad/s" derivative="1"/>
    <Float64 name="der(dq1)" valueReference="29" description="Time derivative of dq1: angular velocity of link 1" causality="local" variability="continuous" initial="calculated" declaredType="rad/s2" derivative="2"/>
    <Float64 name="der(q2)" valueReference="30" description="Time derivative of q2: angle of link 2 relative to link 1" causality="local" variability="continuous" initial="calculated" declaredType="rad/s" derivative="3"/>
    <Float64 name="der(dq2)" valueReference="31" description="Time derivative of dq2: angular velocity of link 2 relative to link 1" causality="local" variability="continuous" initial="calculated" declaredType="rad/s2" derivative="4"/>
    <Float64 name="restart_delay" valueReference="32" description="Model Exchange: time from the state event at which a trial fails to the time event at which the next trial starts (0: at the failure event itself); Co-Simulation restarts on the step after the failing one" causality="parameter" variability="fixed" initial="exact" declaredType="s, shown in ms" min="0" start="0.01"/>
    <Float64 name="margin_q1" valueReference="33" description="q1_max - |q1|: how far q1 is inside its failure bound; the trial fails where it reaches 0 (the event indicator of Model Exchange)" causality="local" variability="continuous" initial="calculated" declaredType="rad, shown in deg"/>
    <Float64 name="margin_q2" valueReference="34" description="q2_max - |q2|: how far q2 is inside its failure bound; the trial fails where it reaches 0 (the event indicator of Model Exchange)" causality="local" variability="continuous" initial="calculated" declaredType="rad, shown in deg"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="1" dependencies=""/>
    <Output valueReference="2" dependencies=""/>
    <Output valueReference="3" dependencies=""/>
    <Output valueReference="4" dependencies=""/>
    <Output valueReference="5" dependencies=""/>
    <Output valueReference="6" dependencies=""/>
    <Output valueReference="7" dependencies=""/>
    <Output valueReference="8" dependencies=""/>
    <ContinuousStateDerivative valueReference="28" dependencies="2"/>
    <ContinuousStateDerivative valueReference="29" dependencies="0 1 2 3 4"/>
    <ContinuousStateDerivative valueReference="30" dependencies="4"/>
    <ContinuousStateDerivative valueReference="31" dependencies="0 1 2 3 4"/>
    <InitialUnknown valueReference="1" dependencies="16 20 26"/>
    <InitialUnknown valueReference="2" dependencies="17 21 26"/>
    <InitialUnknown valueReference="3" dependencies="18 20 26"/>
    <InitialUnknown valueReference="4" dependencies="19 21 26"/>
    <InitialUnknown valueReference="5" dependencies="16 18 20 22 23 26"/>
    <InitialUnknown valueReference="6" dependencies="16 18 20 22 23 26"/>
    <InitialUnknown valueReference="7" dependencies=""/>
    <InitialUnknown valueReference="8" dependencies=""/>
    <InitialUnknown valueReference="28"/>
    <InitialUnknown valueReference="29"/>
    <InitialUnknown valueReference="30"/>
    <InitialUnknown valueReference="31"/>
    <EventIndicator valueReference="33" dependencies="1"/>
    <EventIndicator valueReference="34" dependencies="3"/>
  </ModelStructure>
</fmiModelDescription>
