<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="CartPole" instantiationToken="{6f825cd4-22c6-5bab-a277-0f2145e04c13}" description="Cart-pole of Barto, Sutton &amp; Anderson (1983) with friction, as Si &amp; Wang (2001) used it for ADHDP; trials restart at zero after |theta| &gt; 12 deg or |x| &gt; 2.4 m; optional actuator and sensor noise" author="pendubot-adhdp" version="0.1.0" license="MIT OR Apache-2.0" generationTool="fmi-layer 0.1.0" variableNamingConvention="flat">
  <ModelExchange modelIdentifier="CartPole" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" needsCompletedIntegratorStep="false"/>
  <CoSimulation modelIdentifier="CartPole" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" hasEventMode="false"/>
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
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
      <DisplayUnit name="ms" factor="1000"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <Float64Type name="N" unit="N"/>
    <Float64Type name="rad, shown in deg" unit="rad" displayUnit="deg"/>
    <Float64Type name="rad/s, shown in deg/s" unit="rad/s" displayUnit="deg/s"/>
    <Float64Type name="m" unit="m"/>
    <Float64Type name="m/s" unit="m/s"/>
    <Float64Type name="m/s2" unit="m/s2"/>
    <Float64Type name="kg" unit="kg"/>
    <Float64Type name="s" unit="s"/>
    <Float64Type name="rad/s" unit="rad/s"/>
    <Float64Type name="rad/s2" unit="rad/s2"/>
    <Float64Type name="s, shown in ms" unit="s" displayUnit="ms"/>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Initialization, trial starts and ends, termination, saved and restored states"/>
    <Category name="logStatusWarning" description="Messages of calls that return a Warning status"/>
    <Category name="logStatusDiscard" description="Messages of calls that return a Discard status"/>
    <Category name="logStatusError" description="Messages of calls that return an Error status: what was wrong and how to fix it"/>
    <Category name="logStatusFatal" description="Messages of calls that return a Fatal status"/>
    <Category name="logAll" description="Every category above and the model's own"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="120" stepSize="0.02"/>
  <ModelVariables>
    <Float64 name="time" valueReference="65535" description="Simulation time" causality="independent" variability="continuous"/>
    <Float64 name="F" valueReference="0" description="Force on the cart, held constant over the step" causality="input" variability="continuous" declaredType="N" start="0"/>
    <Float64 name="theta" valueReference="1" description="Measured pole angle from upright (with sensor noise)" causality="output" variability="continuous" initial="calculated" declaredType="rad, shown in deg" reinit="true"/>
    <Float64 name="dtheta" valueReference="2" description="Measured pole angular velocity (with sensor noise)" causality="output" variability="continuous" initial="calculated" declaredType="rad/s, shown in deg/s" reinit="true"/>
    <Float64 name="x" valueReference="3" description="Measured cart position (with sensor noise)" causality="output" variability="continuous" initial="calculated" declaredType="m" reinit="true"/>
    <Float64 name="dx" valueReference="4" description="Measured cart velocity (with sensor noise)" causality="output" variability="continuous" initial="calculated" declaredType="m/s" reinit="true"/>
    <Float64 name="r" valueReference="5" description="Reward: 0, or -1 when the true state has left the bounds" causality="output" variability="discrete" initial="calculated" min="-1" max="0"/>
    <Boolean name="failed" valueReference="6" description="The trial has failed" causality="output" variability="discrete" initial="calculated"/>
    <Int32 name="trial" valueReference="7" description="Trial number, 1 for the first" causality="output" variability="discrete" initial="calculated" min="1"/>
    <Int32 name="trial_steps" valueReference="8" description="Steps taken in the current trial, the failing step included (Co-Simulation; 0 under Model Exchange)" causality="output" variability="discrete" initial="calculated" min="0"/>
    <Boolean name="restart" valueReference="9" description="While true, each step starts the next trial from the seeded start stream instead of integrating, as the step after a failure does; set it for one step to end a trial early" causality="input" variability="discrete" start="false"/>
    <Float64 name="g" valueReference="10" description="Gravitational acceleration" causality="parameter" variability="fixed" initial="exact" declaredType="m/s2" min="0" start="9.8"/>
    <Float64 name="cart_mass" valueReference="11" description="Cart mass; &gt; 0" causality="parameter" variability="fixed" initial="exact" declaredType="kg" start="1"/>
    <Float64 name="pole_mass" valueReference="12" description="Pole mass; &gt; 0" causality="parameter" variability="fixed" initial="exact" declaredType="kg" start="0.1"/>
    <Float64 name="half_length" valueReference="13" description="Half the pole length; &gt; 0" causality="parameter" variability="fixed" initial="exact" declaredType="m" start="0.5"/>
    <Float64 name="cart_friction" valueReference="14" description="Friction coefficient of the cart on the track" causality="parameter" variability="fixed" initial="exact" min="0" start="0.0005"/>
    <Float64 name="pole_friction" valueReference="15" description="Friction coefficient of the pole on the cart" causality="parameter" variability="fixed" initial="exact" min="0" start="0.000002"/>
    <Float64 name="theta_max" valueReference="16" description="Failure bound on |theta|; &gt; 0" causality="parameter" variability="fixed" initial="exact" declaredType="rad, shown in deg" start="0.20943951023931956"/>
    <Float64 name="x_max" valueReference="17" description="Failure bound on |x|; &gt; 0" causality="parameter" variability="fixed" initial="exact" declaredType="m" start="2.4"/>
    <Float64 name="theta_spread" valueReference="18" description="Half-width of a uniform random offset of theta at each trial start" causality="parameter" variability="fixed" initial="exact" declaredType="rad, shown in deg" min="0" start="0"/>
    <Float64 name="max_step" valueReference="19" description="Longest RK4 substep inside one communication step (a step of h seconds takes ceil(h / max_step) substeps, at most max_substeps); &gt; 0" causality="parameter" variability="fixed" initial="exact" declaredType="s" start="0.02"/>
    <Float64 name="actuator_noise" valueReference="20" description="Relative amplitude of uniform noise on the applied force" causality="parameter" variability="fixed" initial="exact" min="0" start="0"/>
    <Float64 name="sensor_noise" valueReference="21" description="Relative amplitude of uniform noise on each measured output" causality="parameter" variability="fixed" initial="exact" min="0" start="0"/>
    <Int32 name="seed" valueReference="22" description="Seed of trial starts (stream 0) and noise (stream 2)" causality="parameter" variability="fixed" initial="exact" min="0" start="0"/>
    <Int32 name="max_substeps" valueReference="23" description="Most integrator substeps one doStep may take (a step of h seconds takes ceil(h / max_step) substeps, at most max_substeps); a longer step is refused with an Error status and no effect" causality="parameter" variability="tunable" initial="exact" min="1" max="1000000000" start="10000000"/>
    <Float64 name="der(theta)" valueReference="24" description="Time derivative of theta: the true pole angle from upright (Model Exchange state)" causality="local" variability="continuous" initial="calculated" declaredType="rad/s" derivative="1"/>
    <Float64 name="der(dtheta)" valueReference="25" description="Time derivative of dtheta: the true pole angular velocity (Model Exchange state)" causality="local" variability="continuous" initial="calculated" declaredType="rad/s2" derivative="2"/>
    <Float64 name="der(x)" valueReference="26" description="Time derivative of x: the true cart position (Model Exchange state)" causality="local" variability="continuous" initial="calculated" declaredType="m/s" derivative="3"/>
    <Float64 name="der(dx)" valueReference="27" description="Time derivative of dx: the true cart velocity (Model Exchange state)" causality="local" variability="continuous" initial="calculated" declaredType="m/s2" derivative="4"/>
    <Float64 name="restart_delay" valueReference="28" description="Model Exchange: time from the state event at which a trial fails to the time event at which the next trial starts (0: at the failure event itself); Co-Simulation restarts on the step after the failing one" causality="parameter" variability="fixed" initial="exact" declaredType="s, shown in ms" min="0" start="0.01"/>
    <Float64 name="margin_theta" valueReference="29" description="theta_max - |theta| of the true state; the trial fails where it falls below 0 (the event indicator of Model Exchange)" causality="local" variability="continuous" initial="calculated" declaredType="rad, shown in deg"/>
    <Float64 name="margin_x" valueReference="30" description="x_max - |x| of the true state; the trial fails where it falls below 0 (the event indicator of Model Exchange)" causality="local" variability="continuous" initial="calculated" declaredType="m"/>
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
    <ContinuousStateDerivative valueReference="24" dependencies="2"/>
    <ContinuousStateDerivative valueReference="25" dependencies="0 1 2 4"/>
    <ContinuousStateDerivative valueReference="26" dependencies="4"/>
    <ContinuousStateDerivative valueReference="27" dependencies="0 1 2 4"/>
    <InitialUnknown valueReference="1" dependencies="18 21 22"/>
    <InitialUnknown valueReference="2" dependencies="18 21 22"/>
    <InitialUnknown valueReference="3" dependencies="18 21 22"/>
    <InitialUnknown valueReference="4" dependencies="18 21 22"/>
    <InitialUnknown valueReference="5" dependencies=""/>
    <InitialUnknown valueReference="6" dependencies=""/>
    <InitialUnknown valueReference="7" dependencies=""/>
    <InitialUnknown valueReference="8" dependencies=""/>
    <InitialUnknown valueReference="24"/>
    <InitialUnknown valueReference="25"/>
    <InitialUnknown valueReference="26"/>
    <InitialUnknown valueReference="27"/>
    <EventIndicator valueReference="29" dependencies="1"/>
    <EventIndicator valueReference="30" dependencies="3"/>
  </ModelStructure>
</fmiModelDescription>
