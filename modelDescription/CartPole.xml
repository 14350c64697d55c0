<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="CartPole" guid="{6f825cd4-22c6-5bab-a277-0f2145e04c13}" description="Cart-pole of Barto, Sutton &amp; Anderson (1983) with friction, as Si &amp; Wang (2001) used it for ADHDP; trials restart at zero after |theta| &gt; 12 deg or |x| &gt; 2.4 m; optional actuator and sensor noise" author="pendubot-adhdp" version="0.1.0" license="MIT OR Apache-2.0" generationTool="fmi-layer 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="2">
  <ModelExchange modelIdentifier="CartPole" needsExecutionTool="false" completedIntegratorStepNotNeeded="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <CoSimulation modelIdentifier="CartPole" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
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
    <ScalarVariable name="F" valueReference="0" description="Force on the cart, held constant over the step" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="theta" valueReference="1" description="Measured pole angle from upright (with sensor noise)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg" reinit="true"/>
    </ScalarVariable>
    <ScalarVariable name="dtheta" valueReference="2" description="Measured pole angular velocity (with sensor noise)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s" reinit="true"/>
    </ScalarVariable>
    <ScalarVariable name="x" valueReference="3" description="Measured cart position (with sensor noise)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" reinit="true"/>
    </ScalarVariable>
    <ScalarVariable name="dx" valueReference="4" description="Measured cart velocity (with sensor noise)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s" reinit="true"/>
    </ScalarVariable>
    <ScalarVariable name="r" valueReference="5" description="Reward: 0, or -1 when the true state has left the bounds" causality="output" variability="discrete" initial="calculated">
      <Real min="-1" max="0"/>
    </ScalarVariable>
    <ScalarVariable name="failed" valueReference="6" description="The trial has failed" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="trial" valueReference="7" description="Trial number, 1 for the first" causality="output" variability="discrete" initial="calculated">
      <Integer min="1"/>
    </ScalarVariable>
    <ScalarVariable name="trial_steps" valueReference="8" description="Steps taken in the current trial, the failing step included (Co-Simulation; 0 under Model Exchange)" causality="output" variability="discrete" initial="calculated">
      <Integer min="0"/>
    </ScalarVariable>
    <ScalarVariable name="restart" valueReference="9" description="While true, each step starts the next trial from the seeded start stream instead of integrating, as the step after a failure does; set it for one step to end a trial early" causality="input" variability="discrete">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="g" valueReference="10" description="Gravitational acceleration" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0" start="9.8"/>
    </ScalarVariable>
    <ScalarVariable name="cart_mass" valueReference="11" description="Cart mass; &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="pole_mass" valueReference="12" description="Pole mass; &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="half_length" valueReference="13" description="Half the pole length; &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="cart_friction" valueReference="14" description="Friction coefficient of the cart on the track" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="0.0005"/>
    </ScalarVariable>
    <ScalarVariable name="pole_friction" valueReference="15" description="Friction coefficient of the pole on the cart" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="0.000002"/>
    </ScalarVariable>
    <ScalarVariable name="theta_max" valueReference="16" description="Failure bound on |theta|; &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0.20943951023931956"/>
    </ScalarVariable>
    <ScalarVariable name="x_max" valueReference="17" description="Failure bound on |x|; &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="2.4"/>
    </ScalarVariable>
    <ScalarVariable name="theta_spread" valueReference="18" description="Half-width of a uniform random offset of theta at each trial start" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="max_step" valueReference="19" description="Longest RK4 substep inside one communication step (a step of h seconds takes ceil(h / max_step) substeps, at most max_substeps); &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0.02"/>
    </ScalarVariable>
    <ScalarVariable name="actuator_noise" valueReference="20" description="Relative amplitude of uniform noise on the applied force" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="sensor_noise" valueReference="21" description="Relative amplitude of uniform noise on each measured output" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="seed" valueReference="22" description="Seed of trial starts (stream 0) and noise (stream 2)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="max_substeps" valueReference="23" description="Most integrator substeps one doStep may take (a step of h seconds takes ceil(h / max_step) substeps, at most max_substeps); a longer step is refused with an Error status and no effect" causality="parameter" variability="tunable" initial="exact">
      <Integer min="1" max="1000000000" start="10000000"/>
    </ScalarVariable>
    <ScalarVariable name="der(theta)" valueReference="24" description="Time derivative of theta: the true pole angle from upright (Model Exchange state)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" derivative="2"/>
    </ScalarVariable>
    <ScalarVariable name="der(dtheta)" valueReference="25" description="Time derivative of dtheta: the true pole angular velocity (Model Exchange state)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="3"/>
    </ScalarVariable>
    <ScalarVariable name="der(x)" valueReference="26" description="Time derivative of x: the true cart position (Model Exchange state)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" derivative="4"/>
    </ScalarVariable>
    <ScalarVariable name="der(dx)" valueReference="27" description="Time derivative of dx: the true cart velocity (Model Exchange state)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="5"/>
    </ScalarVariable>
    <ScalarVariable name="restart_delay" valueReference="28" description="Model Exchange: time from the state event at which a trial fails to the time event at which the next trial starts (0: at the failure event itself); Co-Simulation restarts on the step after the failing one" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" displayUnit="ms" min="0" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="margin_theta" valueReference="29" description="theta_max - |theta| of the true state; the trial fails where it falls below 0 (the event indicator of Model Exchange)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="margin_x" valueReference="30" description="x_max - |x| of the true state; the trial fails where it falls below 0 (the event indicator of Model Exchange)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="2" dependencies=""/>
      <Unknown index="3" dependencies=""/>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
    </Outputs>
    <Derivatives>
      <Unknown index="25" dependencies="3"/>
      <Unknown index="26" dependencies="1 2 3 5"/>
      <Unknown index="27" dependencies="5"/>
      <Unknown index="28" dependencies="1 2 3 5"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="2" dependencies="19 22 23"/>
      <Unknown index="3" dependencies="19 22 23"/>
      <Unknown index="4" dependencies="19 22 23"/>
      <Unknown index="5" dependencies="19 22 23"/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="25"/>
      <Unknown index="26"/>
      <Unknown index="27"/>
      <Unknown index="28"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
