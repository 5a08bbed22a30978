//! The shipped robots as a catalogue: what each `assets/robot*.toml` shows, whether its gaits
//! are converged, and where its figures come from. The one place this is written down:
//! `quadgait robot --list` prints it and docs/cli.md's table is checked against it
//! (`tests/it/catalogue.rs`), so neither can drift from the other or from the files.
//!
//! The convergence figure itself lives in each file's header, as one line
//! `# convergence: 15/16 (COMMAND)` or `# convergence: not measured (WHY)`, next to the values
//! it was measured on; an entry only states the claim, and the test checks claim against figure.

/// The project's standard (`quadgait convergence`): the same maintained gaits in at least this
/// many of the 16 conditions at twice the solver iterations and at half the physics step.
pub const CONVERGED_MIN_AGREE_OF_16: u32 = 13;

/// What an entry claims about its robot's numerics.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ConvergenceClaim {
    /// Recorded at ≥ 13 of 16 conditions agreeing.
    Converged,
    /// Recorded, below the standard.
    NotConverged,
    /// No `quadgait convergence` run at this file's own numerics is recorded.
    NotMeasured,
}

impl ConvergenceClaim {
    /// The word `robot --list` and docs/cli.md print.
    pub fn word(self) -> &'static str {
        match self {
            ConvergenceClaim::Converged => "yes",
            ConvergenceClaim::NotConverged => "no",
            ConvergenceClaim::NotMeasured => "not measured",
        }
    }
}

/// One shipped robot file.
#[derive(Clone, Copy, Debug)]
pub struct CatalogueEntry {
    /// File name under `assets/`.
    pub file_name: &'static str,
    /// Short name, as the docs call it.
    pub name: &'static str,
    /// What this robot shows that no other shipped one does.
    pub shows: &'static str,
    /// The claim the file's `# convergence:` line must bear out.
    pub convergence: ConvergenceClaim,
    /// The gaits measured on it, with the paper's constants unless it says otherwise.
    pub measured_gaits: &'static str,
    /// The command that measured them.
    pub source_command: &'static str,
    /// Where its table, chart or section is.
    pub figures_at: &'static str,
}

/// Every shipped robot, the default first.
pub const CATALOGUE: [CatalogueEntry; 8] = [
    CatalogueEntry {
        file_name: "robot.toml",
        name: "default",
        shows: "the answer: the first model at converged numerics (4 iterations, 10 ms) with a stated rubber toe and a 0.5 mm lateral CoM offset; it trots and does not walk",
        convergence: ConvergenceClaim::Converged,
        measured_gaits: "trot in 151 of 151 conditions (0.2°-1.7°, 5000 s), held >= 1000 s in 101; walk in none; swings loaded 0.81-2.43 N",
        source_command: "quadgait sweep --out fig12",
        figures_at: "docs/figures/fig12_default_sweep.csv",
    },
    CatalogueEntry {
        file_name: "robot-one-iteration.toml",
        name: "one-iteration",
        shows: "the paper's Fig. 12 order with the paper's constants, at rapier's one-iteration solve only; at 2-8 iterations or half the step its walk is gone",
        convergence: ConvergenceClaim::NotMeasured,
        measured_gaits: "walk in 53 of 90 conditions at 0.25°-1.14° (up to 1598 cycles), trot in 36 of 36 at 1.35°-1.70° (6-23 cycles); at 4 iterations trot only",
        source_command: "quadgait sweep --robot assets/robot-one-iteration.toml --out fig12",
        figures_at: "docs/figures/fig12_sweep.csv",
    },
    CatalogueEntry {
        file_name: "robot-dead-band.toml",
        name: "dead-band",
        shows: "the one lead: the one-iteration body at 4 iterations with the rubber toe and a 1.25° servo dead band walks at mid θ' and trots at high θ' at every refinement, briefly",
        convergence: ConvergenceClaim::NotConverged,
        measured_gaits: "walk at 0.9°, 1.2°, 1.3° in all three settings (up to 559 s in 600 s), trot at 1.5°-1.7° (<= 26 s); at 1.2° for 3000 s walks of up to 706 s",
        source_command: "quadgait convergence --robot assets/robot-dead-band.toml --out conv_db",
        figures_at: "docs/reproduction.md, \"Results per robot\"",
    },
    CatalogueEntry {
        file_name: "robot-order-closest.toml",
        name: "order-closest",
        shows: "where the order search stopped: its best body (trial 1400) leans the paper's way as a statistic (walk cycles at low θ', trot cycles high) but maintains no gait; the 16/16 agree on no gait",
        convergence: ConvergenceClaim::Converged,
        measured_gaits: "no gait maintained at 0.2°-1.7° in any setting (600 s); of its LF cycles 17-25 % walk at 0.4°-0.6° and 0-1 % at 1.4°-1.6°, 6-8 % trot low and 10-32 % high (worst of 5 members, 2000 s)",
        source_command: "quadgait convergence --robot assets/robot-order-closest.toml --out conv_closest",
        figures_at: "docs/search-order.md, \"The best body past stage 2\"",
    },
    CatalogueEntry {
        file_name: "robot-trot.toml",
        name: "first model",
        shows: "where the project started: round numbers the paper leaves open, at one iteration; trot everywhere, no walk",
        convergence: ConvergenceClaim::NotMeasured,
        measured_gaits: "trot in 151 of 151 conditions (5000 s), held for the whole run up to 1.2°; walk in none",
        source_command: "quadgait sweep --robot assets/robot-trot.toml --out full",
        figures_at: "docs/figures/fig12_sweep_first_model.csv",
    },
    CatalogueEntry {
        file_name: "robot-walk.toml",
        name: "walk",
        shows: "a walk from the paper's start, at σ' = 12 ms/N (not 8) and one iteration, on a narrow tuned body; no trot",
        convergence: ConvergenceClaim::NotMeasured,
        measured_gaits: "σ' = 12: walk in 142 of 151 conditions (1000 s), up to 83 cycles; trot in none",
        source_command: "quadgait sweep --robot assets/robot-walk.toml --sigma 12 --duration-s 1000",
        figures_at: "docs/figures/fig12_walk_variant_sweep.csv",
    },
    CatalogueEntry {
        file_name: "robot-both.toml",
        name: "both gaits",
        shows: "walk and trot on one body at σ' = 12 ms/N and one iteration, interleaved across θ', not ordered by speed; σ' chooses the gait",
        convergence: ConvergenceClaim::NotMeasured,
        measured_gaits: "σ' = 12: walk at 0.55°-1.7° (up to 270 cycles in 600 s), trot at 0.6°-1.55° (6-17 cycles)",
        source_command: "quadgait sweep --robot assets/robot-both.toml --sigma 12 --duration-s 600 --step-deg 0.05",
        figures_at: "docs/figures/both_variant_sweep.csv",
    },
    CatalogueEntry {
        file_name: "robot-fig12.toml",
        name: "Fig. 12 at σ' = 13",
        shows: "the paper's order (walk low, trot high) at σ' = 13 ms/N (not 8) and one iteration",
        convergence: ConvergenceClaim::NotMeasured,
        measured_gaits: "σ' = 13: walk in 69 of 151 conditions (0.29°-1.68°, up to 222 cycles), trot in 25 (1.06°-1.70°, <= 13 cycles)",
        source_command: "quadgait sweep --robot assets/robot-fig12.toml --sigma 13 --duration-s 600",
        figures_at: "docs/figures/fig12_fig12_variant_sweep.csv",
    },
];

/// A file's recorded `# convergence:` line.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum RecordedConvergence {
    /// `N/16`: conditions whose maintained gaits agree in all three settings.
    Agree {
        /// N.
        conditions_agreeing: u32,
        /// The parenthesised rest: the command that measured it.
        note: String,
    },
    /// `not measured (WHY)`.
    NotMeasured {
        /// WHY.
        note: String,
    },
}

impl RecordedConvergence {
    /// The first `# convergence:` line of a robot file's text, if it has a well-formed one.
    pub fn parse(toml_text: &str) -> Option<RecordedConvergence> {
        let rest = toml_text
            .lines()
            .find_map(|l| l.strip_prefix("# convergence:"))?
            .trim();
        let (head, note) = match rest.split_once(" (") {
            Some((head, note)) => (head.trim(), note.trim_end_matches(')').to_owned()),
            None => (rest, String::new()),
        };
        if head == "not measured" {
            return Some(RecordedConvergence::NotMeasured { note });
        }
        let agreeing: u32 = head.strip_suffix("/16")?.parse().ok()?;
        (agreeing <= 16).then_some(RecordedConvergence::Agree {
            conditions_agreeing: agreeing,
            note,
        })
    }

    /// The claim this figure supports, by the project's standard.
    pub fn claim(&self) -> ConvergenceClaim {
        match self {
            RecordedConvergence::Agree {
                conditions_agreeing,
                ..
            } if *conditions_agreeing >= CONVERGED_MIN_AGREE_OF_16 => ConvergenceClaim::Converged,
            RecordedConvergence::Agree { .. } => ConvergenceClaim::NotConverged,
            RecordedConvergence::NotMeasured { .. } => ConvergenceClaim::NotMeasured,
        }
    }

    /// `15/16`, or nothing where not measured.
    pub fn figure(&self) -> Option<String> {
        match self {
            RecordedConvergence::Agree {
                conditions_agreeing,
                ..
            } => Some(format!("{conditions_agreeing}/16")),
            RecordedConvergence::NotMeasured { .. } => None,
        }
    }

    /// The parenthesised note.
    pub fn note(&self) -> &str {
        match self {
            RecordedConvergence::Agree { note, .. } | RecordedConvergence::NotMeasured { note } => {
                note
            }
        }
    }
}

impl CatalogueEntry {
    /// The file's recorded `# convergence:` line, from the compiled-in copy.
    pub fn recorded_convergence(&self) -> Option<RecordedConvergence> {
        shipped_text(self.file_name).and_then(RecordedConvergence::parse)
    }

    /// `yes (15/16)`, `no (8/16)` or `not measured`: the claim with the file's figure.
    pub fn convergence_cell(&self) -> String {
        match self.recorded_convergence().map(|r| r.figure()) {
            Some(Some(figure)) => format!("{} ({figure})", self.convergence.word()),
            Some(None) => self.convergence.word().to_owned(),
            None => format!("{} (unrecorded)", self.convergence.word()),
        }
    }
}

/// The entry for a file name under `assets/`.
pub fn entry(file_name: &str) -> Option<&'static CatalogueEntry> {
    CATALOGUE.iter().find(|e| e.file_name == file_name)
}

/// The compiled-in text of a shipped robot file.
pub fn shipped_text(file_name: &str) -> Option<&'static str> {
    super::assets::SHIPPED
        .iter()
        .find(|(name, _)| *name == file_name)
        .and_then(|(_, bytes)| std::str::from_utf8(bytes).ok())
}

/// The catalogue as the Markdown table docs/cli.md carries (between its `catalogue` markers),
/// with each file's recorded figure in the "converged" column.
pub fn markdown_table() -> String {
    let mut out = String::from(
        "| robot | shows | converged (same gaits at 2× iterations and ½ step) | measured gaits | source |\n\
         | --- | --- | --- | --- | --- |\n",
    );
    for e in &CATALOGUE {
        out.push_str(&format!(
            "| `assets/{}` ({}) | {} | {} | {} | `{}` ({}) |\n",
            e.file_name,
            e.name,
            e.shows,
            e.convergence_cell(),
            e.measured_gaits,
            e.source_command,
            e.figures_at,
        ));
    }
    out
}
