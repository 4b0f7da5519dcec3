//! `footfall view`: the interactive viewer, started on a library, a path and a character.

use std::sync::Arc;

use clap::Args;
use footfall::app::sources::{LibrarySetup, bundled_characters};
use footfall::app::viewer::ViewerInputs;
use footfall::planning::Method;
use footfall::session::prepare;

use super::{CharacterArgs, LibraryArgs, PathArgs, ReadArgs, print_note};

/// Options of `footfall view`.
#[derive(Args)]
pub struct ViewArgs {
    #[command(flatten)]
    pub library: LibraryArgs,
    #[command(flatten)]
    pub path: PathArgs,
    /// The planner it starts with (the panel switches between them).
    #[arg(long, default_value = "best", value_parser = super::methods())]
    pub method: Method,
    #[command(flatten)]
    pub character: CharacterArgs,
    /// Start with no control points (click on the ground to add them).
    #[arg(long)]
    pub empty: bool,
    /// Actions run one per frame, `;`-separated (for tests and scripted screenshots): `add X,Z`, `play`,
    /// `pause`, `time T`, `frame`, `camera YAW,PITCH,DIST[,X,Z]` (degrees and metres, looking at ground point
    /// X,Z), `wait N`, `hover FOOTPRINT`, `numbers`, `only SECTION` (open one panel section), `drop FILE`,
    /// `screenshot FILE`, `quit`; and editing what the path asks (metres and degrees, yaw 0 facing +X, 90 facing
    /// -Z): `path NAME` (a built-in or a JSON file), `tool points|stance|circle|rectangle|stone|start`, `click X,Z`
    /// and `drag X,Z X,Z` (as the mouse does with the current tool), `keepout X,Z,RADIUS`, `rect X,Z,X,Z` (two
    /// corners), `stone X,Z[,left|right]`, `stance X,Z,DEG[,WIDTH]` (the last control point moves to it), `start
    /// X,Z,DEG[,WIDTH]` (the start stance; the first control point moves to it), `facing POINT,DEG` or `facing
    /// POINT,none`, `select point I|region I|stone I|stance|start`, `delete`, `undo`, `redo`, `save FILE` (the path
    /// JSON).
    #[arg(long)]
    pub script: Option<String>,
    /// Print, as each refit ends, how long it took to show its first walk and its final one, and how long from the
    /// edit to the first walk (ms).
    #[arg(long)]
    pub timings: bool,
    #[command(flatten)]
    pub read: ReadArgs,
}

/// Runs `footfall view` until its window is closed.
pub fn run(args: ViewArgs) -> anyhow::Result<()> {
    // Read first: a typo in the script is an error before any loading or a window.
    // The core says which action is wrong; the flag it came in is the command line's to name. A plain error, so the
    // exit code stays 1 as before.
    let script = footfall::app::script::parse(args.script.as_deref().unwrap_or_default())
        .map_err(|e| anyhow::anyhow!("--script {e}"))?;
    let path = args.path.resolve()?;
    // Mirrored steps are appended, so the library serves every planner the viewer offers; the bundled running
    // captures join the walks where the path starts fast enough to run (`view --path jog`), as for fit and render.
    let library = prepare(args.library.load_for(&args.read, &path)?, Method::BEST, &mut print_note);
    let assets = footfall::assets::current();
    let chosen = &args.library.library;
    // The data-set panel lists the bundled sets even when --library names others; none where there are none.
    let mocap = if chosen.is_empty() { assets.mocap()? } else { assets.mocap().unwrap_or_default() };
    let setup = LibrarySetup::discover(&mocap, chosen, args.read.build_options());
    // The bundled running sets are offered where no library is named, ticked where the path started fast enough
    // to take them in; a path drawn to run later ticks them too.
    let setup = match (chosen.is_empty(), assets.running()) {
        (true, Ok(running)) => {
            let has_runs = library.steps.iter().any(|s| s.gait == footfall::motion::steps::Gait::Run);
            setup.with_running(&running, has_runs)
        }
        _ => setup,
    };
    let rig = args.character.load()?;
    let character_file = rig.character.path.clone();
    let inputs =
        ViewerInputs::new(Arc::new(library), setup, rig, character_file, bundled_characters(&assets.characters()))
            .with_method(args.method)
            .with_script(script)
            .with_timings(args.timings);
    let inputs = if args.empty { inputs } else { inputs.with_path(&path) };
    footfall::app::window::run(inputs)?;
    Ok(())
}
