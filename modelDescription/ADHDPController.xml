<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="ADHDPController" guid="{d8afb301-7dc5-56ce-ba19-3f02ba22e1d8}" description="Learning controller with bang-bang (or continuous) torque output, trained online from the plant's state and reward: ADHDP(lambda) (action-dependent heuristic dynamic programming with an eligibility-trace critic), HDP(lambda) (a model network) or model_lqr (a linear model by recursive least squares and its discrete LQR), chosen by the algorithm parameter" author="pendubot-adhdp" version="0.1.0" license="MIT OR Apache-2.0" generationTool="fmi-layer 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="ADHDPController" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.m/rad">
      <BaseUnit kg="1" m="2" s="-2" rad="-1"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
    </Unit>
    <Unit name="1/rad2">
      <BaseUnit rad="-2"/>
    </Unit>
    <Unit name="s2/rad2">
      <BaseUnit s="2" rad="-2"/>
    </Unit>
    <Unit name="1/(N.m)2">
      <BaseUnit kg="-2" m="-4" s="4"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Algorithm">
      <Enumeration>
        <Item name="adhdp" value="0" description="ADHDP(lambda): critic J(x, u), actor through dJ/du; lambda = 0 is ADHDP"/>
        <Item name="hdp" value="1" description="HDP(lambda): critic J(x), a model network, actor through J(model(x, u))"/>
        <Item name="model_lqr" value="2" description="a linear model by recursive least squares and its discrete LQR, re-solved online"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Activation">
      <Enumeration>
        <Item name="bipolar_sigmoid" value="0" description="(1 - e^-z)/(1 + e^-z)"/>
        <Item name="tanh" value="1" description="tanh(z), the same curve as the bipolar sigmoid of 2z"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="StopRule">
      <Enumeration>
        <Item name="half_square" value="0" description="E = e^2/2 &lt; T, Si &amp; Wang"/>
        <Item name="absolute" value="1" description="|e| &lt; T, the paper"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="TraceCycles">
      <Enumeration>
        <Item name="refresh" value="0" description="refreshed gradient each cycle"/>
        <Item name="frozen" value="1" description="the first cycle's trace, unchanged"/>
        <Item name="first_cycle_only" value="2" description="the trace in the first cycle only"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="FailureValue">
      <Enumeration>
        <Item name="critic" value="0" description="the critic's output"/>
        <Item name="zero" value="1" description="0, the value of the terminal state"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="CriticRule">
      <Enumeration>
        <Item name="through_current" value="0" description="through J(t) as eq. 19-20 print it, Si &amp; Wang"/>
        <Item name="temporal_difference" value="1" description="J(t-1) toward r + gamma J(t)"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="CriticAction">
      <Enumeration>
        <Item name="continuous" value="0" description="the actor's continuous u"/>
        <Item name="applied" value="1" description="the applied action +-1"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="ActorRule">
      <Enumeration>
        <Item name="gradient" value="0" description="gradient of J - Uc through dJ/du, eq. 3 and 5"/>
        <Item name="compare" value="1" description="toward the better of J(x, +1) and J(x, -1)"/>
        <Item name="random_sign" value="2" description="dJ/du with a random sign, a diagnostic control"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="TraceKind">
      <Enumeration>
        <Item name="accumulating" value="0" description="eq. 20"/>
        <Item name="replacing" value="1" description="each weight's trace: the gradient where it is at least the decayed trace in size"/>
        <Item name="dutch" value="2" description="the decayed trace plus (1 - lc e . grad) grad, van Seijen &amp; Sutton"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="ModelAction">
      <Enumeration>
        <Item name="surrogate" value="0" description="the model's torque input tau_max u, a smooth surrogate of the bang-bang torque"/>
        <Item name="applied" value="1" description="the model at the applied torque, straight through the sign"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="ModelTarget">
      <Enumeration>
        <Item name="increment" value="0" description="the scaled change of the state over the step"/>
        <Item name="next_state" value="1" description="the scaled next state"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="LqrExplore">
      <Enumeration>
        <Item name="random_surface" value="0" description="tau_max sign(w . x) with w drawn at each trial start"/>
        <Item name="random_sign" value="1" description="a random torque sign at each step"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Actuation">
      <Enumeration>
        <Item name="bang_bang" value="0" description="tau_max sign(u): +tau_max if u &gt; 0, else -tau_max"/>
        <Item name="continuous" value="1" description="tau_max u, saturated at +-tau_max (model_lqr: the saturated -Kx)"/>
      </Enumeration>
    </SimpleType>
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
    <ScalarVariable name="q1" valueReference="0" description="Plant state: angle of link 1 from upright" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="dq1" valueReference="1" description="Plant state: angular velocity of link 1" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="q2" valueReference="2" description="Plant state: angle of link 2 relative to link 1" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="dq2" valueReference="3" description="Plant state: angular velocity of link 2" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="r" valueReference="4" description="Reward from the plant: 0, or -1 at a failure (ends the trial)" causality="input" variability="discrete">
      <Real min="-1" max="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="save_weights" valueReference="5" description="Set true to save the weights to weights_file at the next step (on the rising edge)" causality="input" variability="discrete">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="u" valueReference="6" description="Continuous action before the sign: the action network's output in (-1, 1) after this step's training (adhdp, hdp), -Kx/tau_max (model_lqr)" causality="output" variability="discrete" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="tau" valueReference="7" description="Torque: +tau_max if u &gt; 0, else -tau_max (actuation = bang_bang), or tau_max u within +-tau_max (continuous); 0 before the first step" causality="output" variability="discrete" initial="exact">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="J" valueReference="8" description="Critic output J(t): the estimated discounted sum of rewards to come (model_lqr: -x'Xx)" causality="output" variability="discrete" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="e_c" valueReference="9" description="Critic error r + gamma J(t) - J(t-1) after the last critic cycle" causality="output" variability="discrete" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="e_a" valueReference="10" description="Actor error J(t) - Uc after the last actor cycle" causality="output" variability="discrete" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="trial" valueReference="11" description="Trial the learner is in: 1 for the first, +1 after each failure" causality="output" variability="discrete" initial="exact">
      <Integer min="0" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="critic_cycles" valueReference="12" description="Critic training cycles used in this step" causality="output" variability="discrete" initial="exact">
      <Integer min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="actor_cycles" valueReference="13" description="Actor training cycles used in this step" causality="output" variability="discrete" initial="exact">
      <Integer min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="lr_c" valueReference="14" description="Critic learning rate for the next step" causality="output" variability="discrete" initial="exact">
      <Real start="0.3"/>
    </ScalarVariable>
    <ScalarVariable name="lr_a" valueReference="15" description="Actor learning rate for the next step" causality="output" variability="discrete" initial="exact">
      <Real start="0.3"/>
    </ScalarVariable>
    <ScalarVariable name="divergences" valueReference="16" description="Steps whose training went non-finite and was rolled back" causality="output" variability="discrete" initial="exact">
      <Integer min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="reinitializations" valueReference="17" description="Weight re-initialisations by the stuck rule" causality="output" variability="discrete" initial="exact">
      <Integer min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="e_m" valueReference="18" description="The model's prediction error on the last transition, before learning from it, in the networks' input scaling (hdp, model_lqr; 0 without a model)" causality="output" variability="discrete" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="settled" valueReference="19" description="The actor is settled (settle_steps): it trains again after the next failure" causality="output" variability="discrete" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="designs" valueReference="20" description="model_lqr: gains designed from a fitted model" causality="output" variability="discrete" initial="exact">
      <Integer min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="kept_gains" valueReference="21" description="model_lqr: gain updates refused (singular regressor, model not stabilizable, Riccati failure), the last good gain kept" causality="output" variability="discrete" initial="exact">
      <Integer min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="gain_q1" valueReference="22" description="model_lqr: the gain K in use, tau = tau_max sign(-K x), its q1 entry (0 before the first model)" causality="output" variability="discrete" initial="exact">
      <Real unit="N.m/rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="gain_dq1" valueReference="23" description="model_lqr: the gain K in use, tau = tau_max sign(-K x), its dq1 entry (0 before the first model)" causality="output" variability="discrete" initial="exact">
      <Real unit="N.m.s/rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="gain_q2" valueReference="24" description="model_lqr: the gain K in use, tau = tau_max sign(-K x), its q2 entry (0 before the first model)" causality="output" variability="discrete" initial="exact">
      <Real unit="N.m/rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="gain_dq2" valueReference="25" description="model_lqr: the gain K in use, tau = tau_max sign(-K x), its dq2 entry (0 before the first model)" causality="output" variability="discrete" initial="exact">
      <Real unit="N.m.s/rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="algorithm" valueReference="26" description="Learner: ADHDP(lambda) (lambda = 0 is ADHDP), HDP(lambda) with a model network, or a linear model's LQR re-solved online" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Algorithm" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="lambda" valueReference="27" description="Eligibility-trace decay lambda (0: plain ADHDP)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1" start="0.85"/>
    </ScalarVariable>
    <ScalarVariable name="gamma" valueReference="28" description="Discount factor gamma" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1" start="0.85"/>
    </ScalarVariable>
    <ScalarVariable name="n_hidden" valueReference="29" description="Hidden neurons of every network (structural)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="16" start="6"/>
    </ScalarVariable>
    <ScalarVariable name="activation" valueReference="30" description="Activation of the hidden layers of the actor and critic" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Activation" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="biases" valueReference="31" description="Biases in the hidden layers and outputs" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="init_range" valueReference="32" description="Initial weights uniform in [-init_range, init_range)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="scale_q1" valueReference="33" description="Input scaling of q1: the networks see q1 divided by this; &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="0.6981317007977318"/>
    </ScalarVariable>
    <ScalarVariable name="scale_dq1" valueReference="34" description="Input scaling of dq1: the networks see dq1 divided by this; &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="4.1887902047863905"/>
    </ScalarVariable>
    <ScalarVariable name="scale_q2" valueReference="35" description="Input scaling of q2: the networks see q2 divided by this; &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="0.20943951023931956"/>
    </ScalarVariable>
    <ScalarVariable name="scale_dq2" valueReference="36" description="Input scaling of dq2: the networks see dq2 divided by this; &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="4.1887902047863905"/>
    </ScalarVariable>
    <ScalarVariable name="Nc" valueReference="37" description="Maximum critic training cycles per step" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="10000" start="50"/>
    </ScalarVariable>
    <ScalarVariable name="Tc" valueReference="38" description="Critic stop threshold (see stop_rule)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="Na" valueReference="39" description="Maximum actor training cycles per step" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="10000" start="100"/>
    </ScalarVariable>
    <ScalarVariable name="Ta" valueReference="40" description="Actor stop threshold (see stop_rule)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="0.005"/>
    </ScalarVariable>
    <ScalarVariable name="Uc" valueReference="41" description="Desired ultimate objective of the actor error J - Uc" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="stop_rule" valueReference="42" description="Inner-loop stop rule: when a critic or actor cycle loop stops before its Nc or Na cycles" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="StopRule" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="lc0" valueReference="43" description="Initial critic learning rate" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="0.3"/>
    </ScalarVariable>
    <ScalarVariable name="la0" valueReference="44" description="Initial actor learning rate" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="0.3"/>
    </ScalarVariable>
    <ScalarVariable name="lr_decrement" valueReference="45" description="Subtracted from both learning rates every lr_every steps" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="lr_every" valueReference="46" description="Steps between learning-rate decrements (0: constant rates)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" start="5"/>
    </ScalarVariable>
    <ScalarVariable name="lr_threshold" valueReference="47" description="A rate that falls below this is set to lr_floor" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="lr_floor" valueReference="48" description="Final learning rate" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="0.005"/>
    </ScalarVariable>
    <ScalarVariable name="lr_reset_each_trial" valueReference="49" description="Restart the learning-rate schedule at every trial (else once per run)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="trace_cycles" valueReference="50" description="How the eligibility trace is used over the critic cycles of one step" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="TraceCycles" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="failure_value" valueReference="51" description="The critic's target J(t) at a failure" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="FailureValue" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="gamma_in_critic_gradient" valueReference="52" description="Scale the critic step by gamma (Si &amp; Wang's program)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="critic_renorm" valueReference="53" description="Divide a critic layer by its largest |weight| above this (0: never)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="1.5"/>
    </ScalarVariable>
    <ScalarVariable name="actor_renorm" valueReference="54" description="Divide an actor layer by its largest |weight| above this (0: never)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="stuck_reinit" valueReference="55" description="Re-initialise all weights when the last failed trials have nearly equal lengths" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="stuck_trials" valueReference="56" description="Failed trials compared by the stuck rule" causality="parameter" variability="fixed" initial="exact">
      <Integer min="2" max="1000" start="3"/>
    </ScalarVariable>
    <ScalarVariable name="stuck_tolerance" valueReference="57" description="Trial lengths within this many steps count as equal" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" start="5"/>
    </ScalarVariable>
    <ScalarVariable name="settle_steps" valueReference="58" description="A trial this long settles the actor: it trains again only after the next failure (0: never)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" start="6000"/>
    </ScalarVariable>
    <ScalarVariable name="learning" valueReference="59" description="Train the networks; false freezes them (evaluation)" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="tau_max" valueReference="60" description="Magnitude of the bang-bang torque; &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="seed" valueReference="61" description="Seed of the initial weights and re-initialisations (ChaCha8, stream 1)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="critic_rule" valueReference="62" description="The critic's error and update rule" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="CriticRule" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="critic_action" valueReference="63" description="The action the critic sees" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="CriticAction" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="actor_rule" valueReference="64" description="The actor's update rule" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="ActorRule" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="compare_margin" valueReference="65" description="With actor_rule = compare: the agreement u a* the actor is trained to" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="trace_kind" valueReference="66" description="Kind of eligibility trace of the critic (eq. 19-20)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="TraceKind" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="explore_sigma" valueReference="67" description="Exploration: standard deviation of the correlated noise added to u before the sign (0: none)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="explore_rho" valueReference="68" description="Exploration: step-to-step correlation of the noise" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1" start="0.9"/>
    </ScalarVariable>
    <ScalarVariable name="explore_decay" valueReference="69" description="Exploration: factor on explore_sigma after every failed trial" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="forward_view" valueReference="70" description="At each failure, also fit the critic to the recorded trial's lambda-returns (eq. 17-18, offline)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="forward_view_rate" valueReference="71" description="Critic learning rate of the offline forward-view fit" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="forward_view_passes" valueReference="72" description="Passes of the offline forward-view fit over the trial" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="10" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="model_action" valueReference="73" description="hdp: how the actor's gradient reaches u through the bang-bang torque" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="ModelAction" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="model_target" valueReference="74" description="hdp: what the model network predicts" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="ModelTarget" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="lm" valueReference="75" description="hdp: learning rate of the model network" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="Nm" valueReference="76" description="hdp: maximum model training cycles per transition" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="10000" start="10"/>
    </ScalarVariable>
    <ScalarVariable name="Tm" valueReference="77" description="hdp: model cycles stop when half the squared prediction error is below this" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="0.000001"/>
    </ScalarVariable>
    <ScalarVariable name="rls_forgetting" valueReference="78" description="model_lqr: forgetting factor of the recursive least squares (1: every transition weighs alike)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="lqr_every" valueReference="79" description="model_lqr: steps between gain updates inside a trial (and one after every failure)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" start="5"/>
    </ScalarVariable>
    <ScalarVariable name="lqr_min_transitions" valueReference="80" description="model_lqr: transitions before the first model" causality="parameter" variability="fixed" initial="exact">
      <Integer min="5" start="5"/>
    </ScalarVariable>
    <ScalarVariable name="lqr_q1" valueReference="81" description="model_lqr: weight of q1 in the LQR cost (diagonal of Q)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/rad2" min="0" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="lqr_dq1" valueReference="82" description="model_lqr: weight of dq1 in the LQR cost (diagonal of Q)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s2/rad2" min="0" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="lqr_q2" valueReference="83" description="model_lqr: weight of q2 in the LQR cost (diagonal of Q)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/rad2" min="0" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="lqr_dq2" valueReference="84" description="model_lqr: weight of dq2 in the LQR cost (diagonal of Q)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s2/rad2" min="0" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="lqr_r" valueReference="85" description="model_lqr: weight R of the torque in the LQR cost; &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/(N.m)2" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="lqr_explore" valueReference="86" description="model_lqr: the torque before the first model" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="LqrExplore" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="lqr_delay" valueReference="87" description="model_lqr: steps the master delays the torque (0: Gauss-Seidel or dependency order; 1: FMUs stepped side by side, as libcosim and fmpy's simulate_ssp do)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="actuation" valueReference="88" description="How the action becomes the torque: bang-bang tau_max sign(u) (the paper), or continuous tau_max u within +-tau_max" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Actuation" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="weights_file" valueReference="89" description="JSON weights file: loaded at initialization when it exists, saved at termination (fmi2Terminate, fmi3Terminate) and on save_weights; empty for none; tunable: set after initialization, it only moves where the next save goes" causality="parameter" variability="tunable" initial="exact">
      <String start=""/>
    </ScalarVariable>
    <ScalarVariable name="pretrained" valueReference="90" description="Start from the weights packed in this FMU's resources/ for the chosen algorithm (adhdp and model_lqr have them; trained by the project's learners, held-out rates in docs/controller-fmu.md), unless weights_file names an existing file" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="7" dependencies="1 2 3 4 5"/>
      <Unknown index="8" dependencies="1 2 3 4 5"/>
      <Unknown index="9" dependencies="1 2 3 4 5"/>
      <Unknown index="10" dependencies="1 2 3 4 5"/>
      <Unknown index="11" dependencies="1 2 3 4 5"/>
      <Unknown index="12" dependencies="1 2 3 4 5"/>
      <Unknown index="13" dependencies="1 2 3 4 5"/>
      <Unknown index="14" dependencies="1 2 3 4 5"/>
      <Unknown index="15" dependencies="1 2 3 4 5"/>
      <Unknown index="16" dependencies="1 2 3 4 5"/>
      <Unknown index="17" dependencies="1 2 3 4 5"/>
      <Unknown index="18" dependencies="1 2 3 4 5"/>
      <Unknown index="19" dependencies="1 2 3 4 5"/>
      <Unknown index="20" dependencies="1 2 3 4 5"/>
      <Unknown index="21" dependencies="1 2 3 4 5"/>
      <Unknown index="22" dependencies="1 2 3 4 5"/>
      <Unknown index="23" dependencies="1 2 3 4 5"/>
      <Unknown index="24" dependencies="1 2 3 4 5"/>
      <Unknown index="25" dependencies="1 2 3 4 5"/>
      <Unknown index="26" dependencies="1 2 3 4 5"/>
    </Outputs>
  </ModelStructure>
</fmiModelDescription>
