//! The call-state tables of FMI 2.0 and FMI 3.0, transcribed once, as data.
//!
//! FMI 2.0 gives one table per interface (a row per function, a column per state, `x` where the
//! call is allowed and a number where it is allowed under a condition); they are copied here mark
//! for mark in the standard's own column order. FMI 3.0 gives no table: each state's section lists
//! its "Allowed Function Calls" (and the super states *FMU State Settable* and *Initialized* list
//! theirs); the tables below gather those lists into the same shape, one column per state, with a
//! letter for each condition the sections state on the variables. Every table names the sections
//! it comes from; the legends say what each mark means in the standard's words.
//!
//! A `.` is a call the state does not allow. Whether an FMU must also offer a function at all
//! (its capability flags) is not in these tables: see [`crate::rules`].

/// The standard a table belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Standard {
    Fmi2,
    Fmi3,
}

/// The interface of an instance.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Interface {
    CoSimulation,
    ModelExchange,
}

impl Interface {
    pub fn name(self) -> &'static str {
        match self {
            Self::CoSimulation => "Co-Simulation",
            Self::ModelExchange => "Model Exchange",
        }
    }
}

/// Declares [`State`] as a row per state: the words that name its column in the tables' header
/// lines, and its name in the standards' text.
macro_rules! states {
    ($($state:ident: $($word:literal)|+ => $name:literal,)*) => {
        /// A state of the standards' state machines (FMI 3.0's Step Mode is FMI 2.0's Step Complete).
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub enum State {
            $($state,)*
        }

        impl State {
            /// The state whose column a header word names.
            fn of_column(word: &str) -> Option<Self> {
                match word {
                    $($($word)|+ => Some(Self::$state),)*
                    _ => None,
                }
            }

            /// The state's name in FMI 2.0's text.
            fn text(self) -> &'static str {
                match self {
                    $(Self::$state => $name,)*
                }
            }
        }
    };
}

states! {
    StartEnd: "start" => "start, end",
    Instantiated: "inst" => "Instantiated",
    InitializationMode: "init" => "Initialization Mode",
    StepComplete: "stepComplete" | "step" => "Step Complete",
    StepInProgress: "stepInProgress" => "Step In Progress",
    StepFailed: "stepFailed" => "Step Failed",
    StepCanceled: "stepCanceled" => "Step Canceled",
    EventMode: "event" => "Event Mode",
    ContinuousTimeMode: "continuousTime" => "Continuous-Time Mode",
    Terminated: "terminated" => "Terminated",
    Error: "error" => "Error",
    Fatal: "fatal" => "Fatal",
}

impl State {
    /// The state's name in `standard`'s text: FMI 3.0 calls Step Complete Step Mode.
    pub fn name(self, standard: Standard) -> &'static str {
        if (self, standard) == (Self::StepComplete, Standard::Fmi3) { "Step Mode" } else { self.text() }
    }
}

/// One cell of a table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Cell {
    /// `.`: the state does not allow the call.
    No,
    /// `x`: allowed.
    Yes,
    /// Allowed when the condition of the table's legend holds.
    If(char),
}

/// One call-state table: an interface of a standard, transcribed in a file of `tables/`: a line
/// naming the sections of the standard it comes from, a header line naming the columns, then a
/// row per function.
pub struct Table {
    /// (mark, its meaning in the standard's words) for each condition mark of the table.
    pub legend: &'static [(char, &'static str)],
    text: &'static str,
}

impl Table {
    /// The sections of the standard the table comes from: the file's first line.
    pub fn source(&self) -> &'static str {
        self.text.lines().next().and_then(|l| l.strip_prefix("// ")).expect("a source line")
    }

    /// The states of the columns, from the file's header line (`// function` and a word per
    /// column: `start` for start and end, `step` for FMI 3.0's Step Mode).
    pub fn columns(&self) -> Vec<State> {
        let header = self.text.lines().find_map(|l| l.strip_prefix("// function")).expect("a header line");
        let column =
            |word: &str| State::of_column(word).unwrap_or_else(|| panic!("{}: unknown column {word}", self.source()));
        header.split_whitespace().map(column).collect()
    }

    /// The rows: (function, a cell per column).
    pub fn rows(&self) -> Vec<(&'static str, Vec<Cell>)> {
        let columns = self.columns().len();
        self.text
            .lines()
            .map(str::trim)
            .filter(|l| !l.is_empty() && !l.starts_with("//"))
            .map(|line| {
                let mut words = line.split_whitespace();
                let function = words.next().expect("a function name");
                let cells: Vec<Cell> = words
                    .map(|w| match w {
                        "." => Cell::No,
                        "x" => Cell::Yes,
                        m if m.len() == 1 => Cell::If(m.chars().next().expect("one char")),
                        m => panic!("{function}: unreadable mark {m}"),
                    })
                    .collect();
                assert_eq!(cells.len(), columns, "{function}: one mark per column");
                (function, cells)
            })
            .collect()
    }

    /// The cell of `function` in `state`, or None when the table has no row for it (a function
    /// of another interface) or no column for the state.
    pub fn cell(&self, function: &str, state: State) -> Option<Cell> {
        let column = self.columns().iter().position(|c| *c == state)?;
        self.rows().into_iter().find(|(f, _)| *f == function).map(|(_, cells)| cells[column])
    }

    pub fn functions(&self) -> Vec<&'static str> {
        self.rows().into_iter().map(|(f, _)| f).collect()
    }

    /// What condition mark `m` means.
    pub fn meaning(&self, m: char) -> &'static str {
        self.legend.iter().find(|(c, _)| *c == m).map_or("?", |(_, text)| text)
    }
}

const FMI2_LEGEND_CS: &[(char, &str)] = &[
    ('1', "for a variable with variability ≠ constant that has initial = exact or approx"),
    ('2', "for a variable with causality = output or variables listed under <ModelStructure><InitialUnknowns>"),
    ('3', "for a variable with variability ≠ constant that has initial = exact, or causality = input"),
    ('6', "for a variable with causality = input or (causality = parameter and variability = tunable)"),
    ('7', "always, but retrieved values are usable for debugging only"),
    ('8', "always, but if status is other than fmi2Terminated, retrieved values are usable for debugging only"),
];

/// FMI 2.0.5, section 4.2.4 (State Machine of Calling Sequence from Master to Slave), the table of
/// allowed function calls of Co-Simulation.
pub const FMI2_CS: Table = Table { legend: FMI2_LEGEND_CS, text: include_str!("../tables/fmi2-co-simulation.txt") };

const FMI2_LEGEND_ME: &[(char, &str)] = &[
    ('1', "for a variable with variability ≠ constant that has initial = exact or approx"),
    ('2', "for a variable with causality = output or variables listed under <ModelStructure><InitialUnknowns>"),
    ('3', "for a variable with variability ≠ constant that has initial = exact, or causality = input"),
    ('4', "for a variable with causality = input, or (causality = parameter and variability = tunable)"),
    (
        '5',
        "for a variable with causality = input and variability = continuous, and for a continuous-time state variable",
    ),
    ('7', "always, but retrieved values are usable for debugging only"),
    ('8', "only for a Pure Discrete-Time FMU"),
];

/// FMI 2.0.5, section 3.2.3 (State Machine of Calling Sequence), the table of allowed function
/// calls of Model Exchange.
pub const FMI2_ME: Table = Table { legend: FMI2_LEGEND_ME, text: include_str!("../tables/fmi2-model-exchange.txt") };

const FMI3_LEGEND: &[(char, &str)] = &[
    (
        's',
        "Instantiated (2.3.2): for variables with variability ≠ constant and with initial = exact or approx \
         (inputs, parameters and continuous-time states with initial = exact are included)",
    ),
    (
        'e',
        "Initialization Mode (2.3.3): for variables with variability ≠ constant and with initial = exact \
         (inputs, parameters and continuous-time states with initial = exact are included)",
    ),
    (
        'v',
        "Event Mode (2.3.5): for variables with causality = input, causality = parameter and variability = tunable, \
         and continuous-time states with reinit = false",
    ),
    (
        'c',
        "Continuous-Time Mode (3.2.1): only for variables with causality = input and variability = continuous, \
         and continuous-time states",
    ),
    (
        't',
        "Step Mode (4.2.1): for variables with causality = input, or causality = parameter and variability = tunable",
    ),
];

/// FMI 3.0.2, the "Allowed Function Calls" of sections 2.3.1 (super state FMU State Settable:
/// fmi3SetDebugLogging, fmi3Reset, fmi3FreeInstance and the FMU-state functions in every state),
/// 2.3.2 (Instantiated; its table of equations also gets start values with fmi3Get{VariableType}),
/// 2.3.3 (Initialization Mode), 2.3.4 (super state Initialized: fmi3GetNominalsOfContinuousStates
/// and fmi3Terminate), 2.3.5 (Event Mode), 2.3.8 (Terminated) and 3.2.1 (Continuous-Time Mode);
/// functions "not allowed in Co-Simulation" belong to this table only.
pub const FMI3_ME: Table = Table { legend: FMI3_LEGEND, text: include_str!("../tables/fmi3-model-exchange.txt") };

/// FMI 3.0.2, the "Allowed Function Calls" of sections 2.3.1-2.3.5 and 2.3.8 as for Model
/// Exchange, and 4.2.1 (Step Mode; fmi3EnterEventMode there only with eventModeUsed, see
/// [`crate::rules`]); the Model Exchange functions are "not allowed in Co-Simulation".
pub const FMI3_CS: Table = Table { legend: FMI3_LEGEND, text: include_str!("../tables/fmi3-co-simulation.txt") };

/// The table of an interface of a standard.
pub fn table(standard: Standard, interface: Interface) -> &'static Table {
    match (standard, interface) {
        (Standard::Fmi2, Interface::CoSimulation) => &FMI2_CS,
        (Standard::Fmi2, Interface::ModelExchange) => &FMI2_ME,
        (Standard::Fmi3, Interface::CoSimulation) => &FMI3_CS,
        (Standard::Fmi3, Interface::ModelExchange) => &FMI3_ME,
    }
}

#[cfg(test)]
mod tests {
    use super::State::*;
    use super::*;

    #[test]
    fn every_table_reads_and_every_condition_has_a_meaning() {
        for t in [&FMI2_CS, &FMI2_ME, &FMI3_CS, &FMI3_ME] {
            for (function, cells) in t.rows() {
                for c in cells {
                    if let Cell::If(m) = c {
                        assert_ne!(t.meaning(m), "?", "{}: {function}: mark {m}", t.source());
                    }
                }
            }
        }
    }

    #[test]
    fn the_transcription_has_the_standards_rows() {
        // FMI 2.0 lists 34 functions for Co-Simulation and 35 for Model Exchange (both with the
        // common ones); the FMI 3.0 tables hold every function of the two interfaces but the
        // instantiation functions, fmi3FreeInstance and fmi3GetVersion.
        assert_eq!(FMI2_CS.functions().len(), 34);
        assert_eq!(FMI2_ME.functions().len(), 35);
        assert_eq!(FMI3_ME.functions().len(), 66);
        assert_eq!(FMI3_CS.functions().len(), 59);
        assert_eq!(FMI2_CS.cell("fmi2GetReal", StepFailed), Some(Cell::If('8')));
        assert_eq!(FMI2_ME.cell("fmi2SetReal", ContinuousTimeMode), Some(Cell::If('5')));
        assert_eq!(FMI2_ME.cell("fmi2DoStep", EventMode), None);
    }

    #[test]
    fn the_columns_are_the_standards_states_under_their_names() {
        let names = |t: &Table, standard| t.columns().into_iter().map(|s| s.name(standard)).collect::<Vec<_>>();
        // FMI 2.0.5's tables head their columns so (sections 3.2.3 and 4.2.4); FMI 3.0.2 names its
        // states in sections 2.3.1-2.3.5, 3.2.1 and 4.2.1.
        assert_eq!(
            names(&FMI2_CS, Standard::Fmi2),
            [
                "start, end",
                "Instantiated",
                "Initialization Mode",
                "Step Complete",
                "Step In Progress",
                "Step Failed",
                "Step Canceled",
                "Terminated",
                "Error",
                "Fatal"
            ]
        );
        assert_eq!(
            names(&FMI2_ME, Standard::Fmi2),
            [
                "start, end",
                "Instantiated",
                "Initialization Mode",
                "Event Mode",
                "Continuous-Time Mode",
                "Terminated",
                "Error",
                "Fatal"
            ]
        );
        assert_eq!(
            names(&FMI3_CS, Standard::Fmi3),
            ["Instantiated", "Initialization Mode", "Event Mode", "Step Mode", "Terminated"]
        );
        assert_eq!(
            names(&FMI3_ME, Standard::Fmi3),
            ["Instantiated", "Initialization Mode", "Event Mode", "Continuous-Time Mode", "Terminated"]
        );
    }
}
