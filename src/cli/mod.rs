//! Subcommands: parse arguments, call the library, print.

mod compare;
mod plan;
mod robot;
mod run;
mod scen;

use clap::{Parser, Subcommand};

#[derive(Parser, Debug)]
#[command(
    name = "gundamq",
    version,
    about = "Navigation simulator and planner suite for mobile robots"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Every planner in grid and continuous mode on the same scenarios (the main job).
    Compare(compare::CompareArgs),
    /// Plan one path on a grid map and print its metrics and a drawing.
    Plan(plan::PlanArgs),
    /// Run a MovingAI `.scen` benchmark file and compare with its optimal lengths.
    Scen(scen::ScenArgs),
    /// Print the differential-drive spec gundamq derives from a URDF.
    Robot(robot::RobotArgs),
    /// Run one episode in a physics world (no planner): goal-seek or constant wheels.
    Run(run::RunArgs),
}

pub fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Compare(args) => compare::run(args),
        Command::Plan(args) => plan::run(args),
        Command::Scen(args) => scen::run(args),
        Command::Robot(args) => robot::run(args),
        Command::Run(args) => run::run(args),
    }
}
