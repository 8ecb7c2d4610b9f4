//! The flags several commands share: the spec's overrides and the multistart (`-D`,
//! `--target`, `--seed`, `--starts`), the optimizer (`--method`), the FEA settings and the
//! MuJoCo model's settings; each turns into the library's options and into the flags
//! report.json's `run` records.

use clap::Args;

#[derive(Clone, Copy, clap::ValueEnum)]
pub enum MethodArg {
    GaussNewton,
    Slsqp,
}

impl MethodArg {
    pub fn method(self) -> softbot::solve::Method {
        match self {
            MethodArg::GaussNewton => softbot::solve::Method::GaussNewton,
            MethodArg::Slsqp => softbot::solve::Method::Slsqp,
        }
    }
}

/// The spec's overrides and the multistart (`compile`, `verify`, `mold`).
#[derive(Args, Clone, Debug)]
pub struct SolveArgs {
    /// Override a top-level parameter, e.g. -D Lga=20mm (repeatable).
    #[arg(short = 'D', value_name = "NAME=VALUE")]
    pub define: Vec<String>,
    /// Override or add a target, e.g. --target mass=21g or --target hitch_segment.Ixx=2.9e-6kg*m^2.
    #[arg(long = "target", value_name = "[SEGMENT.]QUANTITY=VALUE")]
    pub targets: Vec<String>,
    /// Seed of the multistart's Latin hypercube.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Number of starts (the spec's start point, then Latin-hypercube points).
    #[arg(long, default_value_t = 16, value_parser = clap::value_parser!(u64).range(1..=100000))]
    pub starts: u64,
    /// After the targets are met, move to the design least sensitive to the printer's
    /// tolerance among those that meet them (the robust phase; docs/language.md).
    #[arg(long)]
    pub robust: bool,
}

impl SolveArgs {
    pub fn options(&self) -> softbot::solve::Options {
        softbot::solve::Options {
            starts: self.starts as usize,
            seed: self.seed,
            robust: self.robust,
            ..Default::default()
        }
    }

    /// The flags as report.json's `run` records them.
    pub fn flags(&self) -> Vec<String> {
        let mut flags = Vec::new();
        for d in &self.define {
            flags.extend(["-D".to_string(), d.clone()]);
        }
        for t in &self.targets {
            flags.extend(["--target".to_string(), t.clone()]);
        }
        flags.extend(["--seed".to_string(), self.seed.to_string(), "--starts".to_string(), self.starts.to_string()]);
        if self.robust {
            flags.push("--robust".to_string());
        }
        flags
    }
}

/// Settings of the FEA (`verify`, `compile --fea`, `--fea-loop`).
#[derive(Args, Clone, Debug)]
pub struct FeaArgs {
    /// The coarsest mesh level to solve.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=20))]
    pub fea_min_level: u32,
    /// The finest mesh level to try (refinement stops earlier once k changes by < 1 %).
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u32).range(1..=20))]
    pub fea_max_level: u32,
    /// Also solve bending about y and z.
    #[arg(long)]
    pub fea_bending: bool,
    /// Mesh the whole segment, feet included (default: the prisms that count for stiffness).
    #[arg(long)]
    pub fea_whole: bool,
    /// The largest mesh to solve, in nodes (default: what the free memory allows).
    #[arg(long)]
    pub fea_max_nodes: Option<usize>,
    /// Mesh the whole solid even when it is mirror-symmetric (default: only the part the mirror
    /// planes x = 0 and z = 0 leave, a quarter of a symmetric segment, for the same stiffness).
    #[arg(long)]
    pub fea_no_symmetry: bool,
    /// Refine the whole mesh level by level until k changes by < 1 % (the path before issue 14)
    /// instead of grading it towards the re-entrant edges where a thin prism meets a wall and
    /// extrapolating two graded levels to a zero edge size.
    #[arg(long)]
    pub fea_no_grading: bool,
    /// verify, --fea: the largest relative difference between FEA and the closed form that
    /// counts as agreement (exit code 5 beyond it).
    #[arg(long, default_value_t = softbot::fea::agreement::TOLERANCE)]
    pub fea_agreement: f64,
    /// Graded levels: mesh the rest of the solid at this uniform level (default 1; finer
    /// measures the error the graded answer leaves, docs/physics.md).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=20))]
    pub fea_graded_rest: u32,
    /// Graded levels: how fast the element size grows away from a singular edge (mm per mm).
    #[arg(long, default_value_t = softbot::fea::geo::GROWTH)]
    pub fea_growth: f64,
    /// ccx's equation solver: spooles (direct, the default) or iterative-scaling (7× less
    /// memory, 1.7× the time).
    #[arg(long, default_value = "spooles", value_parser = ["spooles", "iterative-scaling"])]
    pub fea_solver: String,
    /// Solve the mesh levels one after the other, each ccx on every core (default: the first
    /// two levels at once, each on half the cores).
    #[arg(long)]
    pub fea_one_level_at_a_time: bool,
    /// --fea-loop: the relative tolerance on the FEA stiffness.
    #[arg(long, default_value_t = 0.02)]
    pub fea_loop_tolerance: f64,
    /// --fea-loop: the most re-solves.
    #[arg(long, default_value_t = 8)]
    pub fea_loop_iterations: usize,
}

impl FeaArgs {
    /// The flags as report.json's `run` records them (all, defaults included; the loop's
    /// only with `fea_loop`).
    pub fn flags(&self, fea_loop: bool) -> Vec<String> {
        let mut flags =
            vec![format!("--fea-min-level={}", self.fea_min_level), format!("--fea-max-level={}", self.fea_max_level)];
        if self.fea_bending {
            flags.push("--fea-bending".to_string());
        }
        if self.fea_whole {
            flags.push("--fea-whole".to_string());
        }
        if let Some(n) = self.fea_max_nodes {
            flags.push(format!("--fea-max-nodes={n}"));
        }
        if self.fea_no_symmetry {
            flags.push("--fea-no-symmetry".to_string());
        }
        if self.fea_no_grading {
            flags.push("--fea-no-grading".to_string());
        }
        if self.fea_graded_rest != 1 {
            flags.push(format!("--fea-graded-rest={}", self.fea_graded_rest));
        }
        if self.fea_growth != softbot::fea::geo::GROWTH {
            flags.push(format!("--fea-growth={}", self.fea_growth));
        }
        if self.fea_solver != "spooles" {
            flags.push(format!("--fea-solver={}", self.fea_solver));
        }
        if self.fea_one_level_at_a_time {
            flags.push("--fea-one-level-at-a-time".to_string());
        }
        if self.fea_agreement != softbot::fea::agreement::TOLERANCE {
            flags.push(format!("--fea-agreement={}", self.fea_agreement));
        }
        if fea_loop {
            flags.push(format!("--fea-loop-tolerance={}", self.fea_loop_tolerance));
            flags.push(format!("--fea-loop-iterations={}", self.fea_loop_iterations));
        }
        flags
    }

    pub fn options(&self) -> softbot::fea::Options {
        let mut o = softbot::fea::Options {
            min_level: self.fea_min_level,
            max_level: self.fea_max_level.max(self.fea_min_level),
            bending: self.fea_bending,
            solid: if self.fea_whole { softbot::fea::Solid::Whole } else { softbot::fea::Solid::Body },
            symmetry: !self.fea_no_symmetry,
            grading: !self.fea_no_grading,
            rest_level: self.fea_graded_rest,
            growth: self.fea_growth,
            solver: softbot::fea::ccx::Solver::from_name(&self.fea_solver).unwrap_or_default(),
            parallel_levels: !self.fea_one_level_at_a_time,
            ..Default::default()
        };
        if let Some(n) = self.fea_max_nodes {
            o.max_nodes = n;
        }
        o
    }
}

/// The MuJoCo model's settings (`--format mjcf`; docs/simulation.md), values with units.
#[derive(Args)]
pub struct SimulationArgs {
    /// MJCF: friction coefficient of the feet on the floor (default 0.8).
    #[arg(long, value_name = "MU")]
    pub friction: Option<String>,
    /// MJCF: pull of one SMA spring when on, e.g. 0.1N (default).
    #[arg(long, value_name = "FORCE")]
    pub sma_force: Option<String>,
    /// MJCF: time constant of an SMA spring's heating and cooling, e.g. 0.05s (default).
    #[arg(long, value_name = "TIME")]
    pub sma_tau: Option<String>,
    /// MJCF: damping ratio of every joint (default 0.5).
    #[arg(long, value_name = "ZETA")]
    pub damping_ratio: Option<String>,
}

impl SimulationArgs {
    /// The settings as `(flag, value)` pairs, for [`softbot::input::simulation`].
    pub fn settings(&self) -> [(&'static str, Option<&str>); 4] {
        [
            ("friction", self.friction.as_deref()),
            ("sma-force", self.sma_force.as_deref()),
            ("sma-tau", self.sma_tau.as_deref()),
            ("damping-ratio", self.damping_ratio.as_deref()),
        ]
    }
}
