"""What the golden comparison runs: the commands (:class:`Command`) and the atlas runs (:class:`Atlas`).

Every argv is a ``cuspidal`` command line; ``{dir}`` stands for the run's temporary directory, where
the item's input files are written first. ``quick`` says what the ``--quick`` subset runs: for a
command, the first k rows of each CSV input (its output is then the first k lines of the golden
output: one line per row), ``True`` (the whole command) or ``False`` (not run); for an atlas, the
number of grid values taken per axis (a sub-grid whose values are bit-identical to golden ones).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from . import inputs

#: Options of every atlas run: no dask (the cheapest backend: in this process), no rerun recording, no
#: progress bar, the summary as JSON on stdout.
ATLAS_RUN = ("--scheduler", "in-process", "--no-rerun", "--no-progress", "--json", "--out", "{dir}/out")


@dataclass(frozen=True)
class Command:
    """One command: ``argv`` (with ``{dir}``), the names of its input files, the ``--quick`` subset."""

    name: str
    argv: tuple[str, ...]
    files: tuple[str, ...] = ()
    quick: bool | dict[str, int] = True


@dataclass(frozen=True)
class Atlas:
    """One atlas run: its axes ((flag or NAME, LO:HI:N or a value), in order), other options, the npz it writes,
    the JSON files it writes besides, and the ``--quick`` sub-grid (values per swept axis)."""

    name: str
    axes: tuple[tuple[str, str], ...]
    options: tuple[str, ...] = ()
    npz: str = "atlas.npz"
    json_files: tuple[str, ...] = ()
    quick: dict[str, int] = field(default_factory=dict)
    chains: bool = False

    def argv(self, axes: tuple[tuple[str, str], ...] | None = None, quick: bool = False) -> list[str]:
        """The command line, with other axis texts if given; ``quick`` drops the oracle sample (and a volume
        draws one section)."""
        out = ["atlas"] + (["--chains"] if self.chains else [])
        for name, text in axes or self.axes:
            out += ["--axis", f"{name}={text}"] if self.chains else [f"--{name}", text]
        options = list(self.options)
        if quick and "--oracle" in options:
            i = options.index("--oracle")
            del options[i:i + 2]
        if quick and sum(":" in text for _, text in self.axes) == 3:
            options += ["--slices", "1"]  # the figures are not compared: draw one section, not six
        return out + options + list(ATLAS_RUN)


def input_files() -> dict[str, str]:
    """Every input file (name -> text), drawn by :mod:`benchmarks.golden.inputs` (``--write`` only)."""
    return {"designs.csv": inputs.design_csv(), "chains.csv": inputs.chain_csv(),
            "chains_deg.csv": inputs.chain_csv_degrees(), "oracle_designs.csv": inputs.oracle_design_csv(),
            "oracle_chains.csv": inputs.oracle_chain_csv()}


def commands(documents: list[str]) -> list[Command]:
    """The command items; ``documents`` are the chain-document file names (catalogue entries, examples)."""
    c = [Command("classify --csv", ("classify", "--csv", "{dir}/designs.csv", "--json"), ("designs.csv",),
                 {"designs.csv": 150}),
         Command("classify --csv --topology", ("classify", "--csv", "{dir}/designs.csv", "--json", "--topology"),
                 ("designs.csv",), {"designs.csv": 150}),
         Command("classify --chains-csv (radians)", ("classify", "--chains-csv", "{dir}/chains.csv", "--json"),
                 ("chains.csv",), {"chains.csv": 80}),
         Command("classify --chains-csv (degrees)", ("classify", "--chains-csv", "{dir}/chains_deg.csv", "--json"),
                 ("chains_deg.csv",), {"chains_deg.csv": 20}),
         Command("oracle --csv", ("oracle", "--csv", "{dir}/oracle_designs.csv", "--json"), ("oracle_designs.csv",),
                 {"oracle_designs.csv": 5}),
         Command("oracle --chains-csv", ("oracle", "--chains-csv", "{dir}/oracle_chains.csv", "--json"),
                 ("oracle_chains.csv",), {"oracle_chains.csv": 3}),
         Command("classify examples/designs.csv", ("classify", "--csv", "{dir}/ex_designs.csv", "--json"),
                 ("ex_designs.csv",)),
         Command("classify examples/chains.csv", ("classify", "--chains-csv", "{dir}/ex_chains.csv", "--json"),
                 ("ex_chains.csv",)),
         Command("oracle --chain examples/chain.json", ("oracle", "--chain", "{dir}/ex_chain.json", "--json"),
                 ("ex_chain.json",)),
         Command("classify one design", ("classify", "--d3", "2", "--d4", "1.5", "--r2", "1", "--json")),
         Command("classify one design --topology",
                 ("classify", "--d3", "3", "--d4", "4", "--r2", "3", "--json", "--topology")),
         Command("classify one design r2=0", ("classify", "--d3", "2", "--d4", "1.5", "--r2", "0", "--json")),
         Command("oracle one design", ("oracle", "--d2", "2", "--d3", "1", "--d4", "4", "--r2", "1", "--json")),
         Command("catalogue --json", ("catalogue", "--json"))]
    for i, doc in enumerate(documents):
        c.append(Command(f"classify --chain {doc}", ("classify", "--chain", "{dir}/" + doc, "--json"), (doc,),
                         quick=i < 4 or doc.startswith("ex_")))
    return c


#: The atlas runs: the paper's Figure 7 (400 x 400 at r2 = 1, with an oracle sample), the 64^3 volume, a
#: topology section, and the chain atlas over the twist alpha3 (degrees on the command line) and d4.
ATLASES = (
    Atlas("atlas figure7 400x400", (("d3", "0.05:4:400"), ("d4", "0.05:5:400"), ("r2", "1")), ("--oracle", "6"),
          json_files=("oracle.json",), quick={"d3": 16, "d4": 16}),
    Atlas("atlas volume 64^3", (("d3", "0.05:4:64"), ("d4", "0.05:5:64"), ("r2", "0.1:3:64")),
          quick={"d3": 6, "d4": 6, "r2": 6}),
    Atlas("atlas topology 100x100", (("d3", "0.05:4:100"), ("d4", "0.05:5:100"), ("r2", "1")), ("--topology",),
          quick={"d3": 8, "d4": 8}),
    Atlas("atlas chains 101x100", (("alpha3", "60:120:101"), ("d4", "0.05:5:100")), ("--oracle", "4"),
          npz="chain_atlas.npz", json_files=("oracle.json",), quick={"alpha3": 8, "d4": 8}, chains=True),
)
