"""Scene files: schema, validation with one-line messages, ``--set`` overrides.

A scene is a TOML file (keys: docs/scene-keys.md, generated from the Field descriptions below). Values are SI unless the key says otherwise.
Everything is checked on load; a bad value raises ``SceneError`` whose message is one line naming
the key, the value and what is allowed.
"""
from __future__ import annotations

import copy
import math
import types
import typing
import tomllib
from pathlib import Path
from typing import Any, Literal, Optional

from pydantic import BaseModel, ConfigDict, Field, PrivateAttr, ValidationError, model_validator

from .threads import PARTICLES_PER_THREAD, available_cores
from .materials import GELS, Scales, lame_parameters, wave_speeds

#: a scene name: a file name, never a path (and its refusal in words)
NAME_PATTERN = r"^[A-Za-z0-9][A-Za-z0-9._+-]{0,127}$"
NAME_RULE = "a scene name is letters, digits and . _ + -, starting with a letter or digit, at most 128 characters"
#: The least Poisson ratio of ``ball.poissons_ratio = "auto"`` (see docs, "Near incompressibility").
DEFAULT_POISSON_NEO_HOOKEAN = 0.499
#: ``"auto"`` raises nu until the impact speed is at most this fraction of the dilatational wave
#: speed (the weakly-compressible convention of SPH: sound at least ten times the flow speed).
AUTO_MACH = 0.1
#: Bond-based springs on a lattice have a fixed Poisson ratio of 1/4 (Cauchy relation).
SPRING_POISSON = 0.25


def read_scene_text(path: str | Path) -> str:
    """A scene file's text; a one-line SceneError for a missing, unreadable or binary file."""
    path = Path(path)
    try:
        return path.read_text()
    except OSError as err:
        raise SceneError(f"scene file {str(path)!r}: {err.strerror or err}") from None
    except UnicodeDecodeError:
        raise SceneError(f"scene file {str(path)!r}: not a text (TOML) file; a result file is read by "
                         "`gelparticles info` or `plot`") from None


def scene_key_reference() -> str:
    """The scene keys as a Markdown table, generated from this schema (docs/scene-keys.md)."""
    def typename(ann) -> str:
        origin, args = typing.get_origin(ann), typing.get_args(ann)
        if origin is Literal:
            return " or ".join(f'"{a}"' for a in args)
        if origin in (typing.Union, types.UnionType):
            return " or ".join(typename(a) for a in args if a is not type(None))
        if origin is list:
            return f"list of {typename(args[0])}"
        return getattr(ann, "__name__", str(ann))

    def default(f) -> str:
        d = f.get_default(call_default_factory=True)
        return "—" if d is None else (f"`{d}`" if not isinstance(d, str) or d else '`""`')

    out = ["| key | type | default | meaning |", "|---|---|---|---|"]
    sections = []
    for name, f in Scene.model_fields.items():
        if f.exclude:
            continue
        ann = f.annotation
        if isinstance(ann, type) and issubclass(ann, _Section):
            sections.append((name, ann))
            continue
        out.append(f"| `{name}` | {typename(ann)} | {default(f)} | {f.description or ''} |")
    for sec, cls in sections:
        for name, f in cls.model_fields.items():
            out.append(f"| `{sec}.{name}` | {typename(f.annotation)} | {default(f)} | {f.description or ''} |")
    return "\n".join(out) + "\n"


def poisson_for_mach(velocity_nd: float, mach: float) -> float:
    """The nu at which V/c_d = mach for V/Vc = velocity_nd (Vc = sqrt(E/rho)).

    rho c_d^2 / E = (1 - nu) / ((1 + nu)(1 - 2 nu)) = P with P = (V/Vc / mach)^2, i.e.
    2 P nu^2 + (P - 1) nu - (P - 1) = 0; the root in [0, 1/2) (P >= 1; 0 below)."""
    P = (velocity_nd / mach) ** 2
    if P <= 1.0:
        return 0.0
    # the same root without the cancellation of -(P - 1) + sqrt(...) at large P
    return 2.0 * (P - 1.0) / ((P - 1.0) + math.sqrt((P - 1.0) ** 2 + 8.0 * P * (P - 1.0)))


def lambda_over_mu(nu: float) -> float:
    """lambda / mu = 2 nu / (1 - 2 nu) of an isotropic solid."""
    return 2.0 * nu / (1.0 - 2.0 * nu)


#: unit roundoff of each run.precision (half the gap between 1 and the next float)
UNIT_ROUNDOFF = {"float32": 2.0 ** -24, "float64": 2.0 ** -53}
#: the largest and smallest normal number of each run.precision
FLOAT_RANGE = {"float32": (1.1754944e-38, 3.4028235e38), "float64": (2.2250738585072014e-308, 1.7976931348623157e308)}
#: room kept on each side of the float range for the products the kernels form of two such figures
#: (force x displacement, stress x volume): every scale figure lies within FLOAT_ROOM of the range
FLOAT_ROOM = 1.0e6
#: the largest pressure rounding the precision may leave, in mu: lambda x unit roundoff of J - 1
#: must stay below this (above it the rounding of the volume change is felt in the shear response)
MAX_PRESSURE_ROUNDING = 0.01


#: material.stabilization = "auto" by point generator. Shells: G = 1, the value whose smoothed F(t)
#: at resolution 12 is nearest the continuum (studies/axisym_fe.py: 5.4 % L2 at V/Vc = 0.8 against
#: 7.0 % at G = 0.3 and 5.7 % at G = 2) with the free ball's l = 2 frequency within 0.7 % of Lamb's
#: (-1.6 / -0.5 / +0.7 % at G = 0.1 / 0.3 / 1). Cubic: 0.1 (l = 2 within 0.8 %; +1.2 % at G = 1).
STABILIZATION_AUTO = {"shells": 1.0, "cubic": 0.1}


class SceneError(ValueError):
    """A scene could not be accepted; ``str(err)`` is one line naming key, value and the rule."""


class _Section(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True, validate_assignment=True, allow_inf_nan=False)


class Ball(_Section):
    radius: float = Field(0.025, gt=0, description="R [m]")
    gel: Optional[Literal["A6B6", "A10B4", "A10B15", "A10B30"]] = Field(
        None, description="a gel of Table I (sets E and rho)")
    youngs_modulus: Optional[float] = Field(None, gt=0, description="E [Pa]")
    density: Optional[float] = Field(None, gt=0, description="rho [kg/m^3]")
    poissons_ratio: Optional[float | Literal["auto"]] = Field(
        None, description="nu in (0, 0.5), or 'auto' (the default for neo-hookean): max(0.499, the nu at "
                          "which V/c_d = 0.1); the spring material fixes 1/4")


class Impact(_Section):
    velocity: Optional[float] = Field(None, gt=0, description="V [m/s]")
    velocity_ratio: Optional[float] = Field(None, gt=0, description="V/Vc")


class Lattice(_Section):
    points: Literal["shells", "cubic"] = Field(
        "shells", description="point generator: 'shells' (concentric Fibonacci shells, a sphere by construction) "
                             "or 'cubic' (simple cubic lattice, surface projected onto the sphere)")
    seed: int = Field(0, ge=0, description="seed of the random shell rotations (lattice.points = 'shells')")
    resolution: int = Field(8, ge=2, le=200, description="particles per radius, R/h")
    horizon: float = Field(2.0, gt=1.0, le=4.0, description="bond horizon in lattice spacings h")
    rotation: list[float] = Field(
        [0.0, 0.0, 0.0], min_length=3, max_length=3, description="orientation of the lattice against the ground: extrinsic x, y, z "
                                     "Euler angles [degrees] (0, 0, 0: lattice planes parallel to the ground)")


class Material(_Section):
    model: Literal["neo-hookean", "gent", "spring"] = Field(
        "neo-hookean", description="'neo-hookean' (state-based correspondence solid, any nu), 'gent' (the same "
                                   "with Gent's strain-stiffening shear part, limit material.gent_limit) or "
                                   "'spring' (bond-based springs, nu fixed at 1/4)")
    gent_limit: Optional[float] = Field(
        None, gt=0, description="with material.model = 'gent': J_m, the limiting value of I1 - 3 (the shear "
                                "stiffness grows as 1/(1 - (I1 - 3)/J_m); neo-Hookean as J_m -> infinity)")
    stabilization: float | Literal["auto"] = Field(
        "auto", description="zero-energy-mode control G (Silling 2017), 0 to 10; 'auto' = 1 on shells, 0.1 on "
                            "the cubic lattice (docs/convergence.md)")
    viscosity: float = Field(0.0, ge=0, description="Kelvin-Voigt viscosity eta [Pa s] (0 = no damping; its loss "
                                                    "grows with frequency: for a gel's flat loss use material.loss_tangent)")
    loss_tangent: float | Literal["gel"] = Field(
        0.0, description="tan(delta) of the shear modulus, flat over material.loss_band (a Prony series, "
                         "gelparticles/prony.py; 0 = elastic), or 'gel': the value ball.gel's row of Table I "
                         "states (A10B4 0.07, A10B30 0.01)")
    loss_band: list[float] = Field([1.0, 1.0e4], min_length=2, max_length=2,
                                   description="[low, high] [Hz]: the band over which material.loss_tangent is held")
    loss_reference: float = Field(50.0, gt=0, description="frequency [Hz] at which the scene's E is the storage "
                                                          "modulus (Table I: E' at 50 Hz); with material.loss_tangent")


class Ground(_Section):
    contact: Literal["barrier", "constraint"] = Field(
        "constraint", description="normal contact: 'constraint' (unilateral constraint z >= h/2, no contact "
                                  "spring; the landing particles' normal approach is lost and reported as "
                                  "energy_dissipated_fraction) or 'barrier' (smooth log barrier over ground.ramp h, "
                                  "conservative but with a contact layer that rings: docs/contact.md)")
    friction: float = Field(0.0, ge=0, description="Coulomb coefficient (0 = frictionless)")
    stiffness: float | Literal["auto"] = Field(
        "auto", description="barrier stiffness: the contact pressure, in E, that holds a particle centre at "
                            "h/2; 'auto' = rho c_d^2 / E (the gel's P-wave modulus lambda + 2 mu, in E): the "
                            "ground is as stiff as the lattice's own compression, no softer contact layer")
    ramp: float = Field(0.5, gt=0, le=4.0, description="activation distance of the ground barrier, in h "
                                                       "(0.5: it acts from the ball's nominal surface, h/2 beyond the "
                                                       "outer particle centres, so the ball touches when the sphere R does)")
    damping: float = Field(0.0, ge=0, le=0.3, description="normal contact damping ratio zeta (0 = none)")
    adhesion: float = Field(0.0, ge=0, description="work of adhesion gamma [J/m^2] between gel and floor "
                                                   "(0 = none; a short-range pull, docs/adding-a-term.md)")
    adhesion_range: float = Field(0.5, gt=0, le=4.0, description="range of the adhesive pull beyond the ball's "
                                                                 "nominal surface, in h (at most ground.ramp)")


class Analysis(_Section):
    smoothing: float = Field(0.33, gt=0, description="moving-average window of F(t) [tau_c]")
    smoothing_s: Optional[float] = Field(None, gt=0, description="moving-average window [s]")
    prominence: float = Field(0.05, gt=0, lt=1, description="peak rule: least prominence of a peak, as a "
                                                            "fraction of the largest smoothed F; also the bar of "
                                                            "the late-hill rule (sweep --rule late-hill)")
    sensor_frequency: float = Field(0.0, ge=0, description="natural frequency [Hz] of the force sensor (a plate on "
                                                           "load cells): F(t) passes a second-order system before the "
                                                           "smoothing; 0 = off, the contact force itself")
    sensor_damping: float = Field(0.1, gt=0, le=2.0, description="damping ratio of the force sensor (with "
                                                                 "analysis.sensor_frequency > 0)")


class Run(_Section):
    safety: float = Field(0.7, gt=0, le=10, description="time step = safety x stable limit")
    dt: Optional[float] = Field(None, gt=0, description="fixed time step [s] (overrides safety)")
    adaptive: bool = Field(True, description="re-estimate the stable step during the run")
    step_bound: Literal["global", "measured"] = Field(
        "global", description="stable-step bound of the adaptive step: 'global' (the largest stiffening anywhere "
                              "times the whole ball's rest frequency) "
                              "or 'measured' (twice the largest frequency^2 of the deformed ball, by power "
                              "iteration every 128 steps, never above 'global'; the barrier's own step "
                              "proposals stay on 'global', so it pays with ground.contact = 'constraint'; not "
                              "the default: a lower-bound estimate, it let a resolution-14 run at V/Vc = 0.88 "
                              "blow up after take-off: docs/speed.md)")
    duration: Optional[float] = Field(None, gt=0, description="simulated time [s] (default: until take-off)")
    max_duration_nd: float = Field(30.0, gt=0, description="safety cap on simulated time [tau_c]")
    precision: Literal["float32", "float64"] = Field("float32", description="floating-point precision of the kernels")
    device: str = Field("cpu", pattern=r"^(cpu|cuda(:[0-9]+)?)$", description="warp device: cpu or cuda[:N]")
    bond_loop: Literal["auto", "pairs", "gather"] = Field(
        "auto", description="bond loop of the neo-hookean force: 'pairs' (each bond once, scattered to both "
                            "ends), 'gather' (each bond from both ends, no atomics); 'auto' = pairs on the CPU, "
                            "gather on CUDA")
    threads: int | Literal["auto"] = Field(
        "auto", description="CPU threads one run's launches are split over (gelparticles.threads): 'auto' = "
                            "every core this process may use (a sweep's or ladder's job: the cores it was given), "
                            "at most one per 125 particles; "
                            "at most that many; 1 on a CUDA device. F(t) is the same bit for bit for a given "
                            "count and within float rounding across counts; not part of the scene's identity")
    observe_every: int = Field(4, ge=1, description="record energies, alpha, R_m every k steps")
    save_every: int = Field(0, ge=0, description="save positions every k steps (0 = never)")
    energy_tolerance: float = Field(0.05, gt=0, description="guard: relative growth of total energy")
    max_steps: int = Field(100_000_000, ge=1, description="size guard: a scene whose estimated step count (the "
                                                           "expected duration over the first stable step; the "
                                                           "adaptive step only adds to it) exceeds it is refused "
                                                           "before anything is built; raise it to run longer")
    max_particles: int = Field(5_000_000, ge=1, description="size guard: a scene whose estimated particle count "
                                                             "(4/3 pi resolution^3) exceeds it is refused before "
                                                             "anything is built; raise it to run larger balls")


#: scene keys outside a scene's identity (Scene.identity_dict)
IDENTITY_FREE = ("run.threads",)


class Scene(_Section):
    """A validated scene. Build with ``Scene.from_toml(path)``, ``Scene.from_dict(d)`` or keywords."""

    name: str = Field("scene", pattern=NAME_PATTERN,
                      description="the scene's name (result file out/<name>.h5): letters, digits and . _ + -, "
                                  "starting with a letter or digit (a file name, never a path)")
    description: str = Field("", description="free text")
    gravity: float = Field(0.0, ge=0, description="g [m/s^2], pointing down (0 = off)")
    ball: Ball = Field(default_factory=Ball)
    impact: Impact = Field(default_factory=Impact)
    lattice: Lattice = Field(default_factory=Lattice)
    material: Material = Field(default_factory=Material)
    ground: Ground = Field(default_factory=Ground)
    analysis: Analysis = Field(default_factory=Analysis)
    run: Run = Field(default_factory=Run)
    source_text: str = Field("", exclude=True, repr=False)
    #: what the --set overrides replaced (a gel for an explicit E and density, ...): the CLI says so
    _override_notes: list[str] = PrivateAttr(default_factory=list)

    @property
    def override_notes(self) -> list[str]:
        return list(self._override_notes)

    @model_validator(mode="after")
    def _exclusive(self):
        b, i = self.ball, self.impact
        if b.gel is not None and b.youngs_modulus is not None:
            raise ValueError("ball.gel and ball.youngs_modulus are both given: give one")
        if b.gel is not None and b.density is not None:
            raise ValueError("ball.gel and ball.density are both given: give one")
        if b.gel is None and (b.youngs_modulus is None or b.density is None):
            raise ValueError("ball: give ball.gel (one of %s) or both ball.youngs_modulus and "
                             "ball.density" % ", ".join(GELS))
        if i.velocity is not None and i.velocity_ratio is not None:
            raise ValueError("impact.velocity and impact.velocity_ratio are both given: give one")
        if i.velocity is None and i.velocity_ratio is None:
            raise ValueError("impact: give impact.velocity [m/s] or impact.velocity_ratio (V/Vc)")
        if isinstance(b.poissons_ratio, float) and not 0.0 < b.poissons_ratio < 0.5:
            raise ValueError(f"ball.poissons_ratio = {b.poissons_ratio}: must be in (0, 0.5) or 'auto'")
        if self.material.model == "spring" and isinstance(b.poissons_ratio, float) \
                and not math.isclose(b.poissons_ratio, SPRING_POISSON):
            raise ValueError(f"ball.poissons_ratio = {b.poissons_ratio}: material.model = 'spring' "
                             f"fixes it at {SPRING_POISSON} (bond-based limit)")
        if self.material.model == "spring" and self.material.viscosity > 0:
            raise ValueError(f"material.viscosity = {self.material.viscosity}: needs material.model = "
                             "'neo-hookean' (damping uses the deformation gradient)")
        m = self.material
        lt = m.loss_tangent
        if lt == "gel":
            if b.gel is None or GELS[b.gel].loss_tangent is None:
                stated = ", ".join(g for g in GELS if GELS[g].loss_tangent is not None)
                raise ValueError(f"material.loss_tangent = 'gel': ball.gel = {b.gel!r} has no loss tangent in the "
                                 f"paper (it states one for {stated}); give a number")
        elif not 0.0 <= lt < 1.0:
            raise ValueError(f"material.loss_tangent = {lt}: must be in [0, 1) or 'gel'")
        lossy = lt == "gel" or lt > 0
        lo, hi = m.loss_band
        if not 0.0 < lo < hi:
            raise ValueError(f"material.loss_band = {m.loss_band}: give [low, high] with 0 < low < high [Hz]")
        if not lo <= m.loss_reference <= hi:
            raise ValueError(f"material.loss_reference = {m.loss_reference}: must lie in material.loss_band = "
                             f"{m.loss_band}")
        if not lossy:
            for key in ("loss_band", "loss_reference"):
                if getattr(m, key) != Material.model_fields[key].default:
                    raise ValueError(f"material.{key} = {getattr(m, key)}: not used without material.loss_tangent > 0")
        if lossy and m.model == "spring":
            raise ValueError(f"material.loss_tangent = {lt!r}: needs material.model = 'neo-hookean' or 'gent' "
                             "(the branches use the deformation gradient)")
        if self.material.model == "gent" and self.material.gent_limit is None:
            raise ValueError("material.model = 'gent': give material.gent_limit (J_m, the limiting I1 - 3)")
        if self.material.model != "gent" and self.material.gent_limit is not None:
            raise ValueError(f"material.gent_limit = {self.material.gent_limit}: needs material.model = 'gent'")
        G = self.material.stabilization
        if G != "auto" and not 0.0 <= G <= 10.0:
            raise ValueError(f"material.stabilization = {G}: must be in [0, 10] or 'auto'")
        if self.ground.stiffness != "auto" and not self.ground.stiffness > 0:
            raise ValueError(f"ground.stiffness = {self.ground.stiffness}: must be > 0 or 'auto'")
        g = self.ground
        if g.contact == "constraint":
            # the barrier's keys mean nothing to the constraint: say so rather than ignore them
            for key in ("stiffness", "ramp", "damping"):
                value, default = getattr(g, key), Ground.model_fields[key].default
                if value != default:
                    raise ValueError(f"ground.{key} = {value}: not used with ground.contact = 'constraint' "
                                     "(a barrier setting; remove it or use 'barrier')")
        if g.adhesion > 0 and g.adhesion_range > g.ramp:
            # the ball starts 2 g_hat above the floor: outside the well only if its range <= g_hat
            raise ValueError(f"ground.adhesion_range = {g.adhesion_range}: must not exceed ground.ramp = {g.ramp} "
                             "(the ball must start outside the adhesive well)")
        r = self.run
        # the adaptive step's keys mean nothing to a fixed step: say so rather than drop them
        if r.dt is not None and r.safety != Run.model_fields["safety"].default:
            raise ValueError(f"run.safety = {r.safety}: not used with run.dt = {r.dt} (a fixed step); "
                             "remove one")
        if (r.dt is not None or not r.adaptive) and r.step_bound != Run.model_fields["step_bound"].default:
            why = f"run.dt = {r.dt} (a fixed step)" if r.dt is not None else "run.adaptive = false"
            raise ValueError(f"run.step_bound = {r.step_bound!r}: bounds the adaptive step, not used with {why}")
        if r.threads != "auto":
            if isinstance(r.threads, bool) or r.threads < 1:
                raise ValueError(f"run.threads = {r.threads}: must be >= 1 or 'auto'")
            if r.device != "cpu" and r.threads != 1:
                raise ValueError(f"run.threads = {r.threads}: CPU threads; run.device = {r.device!r} runs on the GPU "
                                 "(leave it 'auto' or 1)")
            cores = len(available_cores())
            if r.threads > cores:
                raise ValueError(f"run.threads = {r.threads}: more than the {cores} cores this process may use")
        if self.analysis.sensor_frequency == 0 and self.analysis.sensor_damping != Analysis.model_fields["sensor_damping"].default:
            raise ValueError(f"analysis.sensor_damping = {self.analysis.sensor_damping}: not used without "
                             "analysis.sensor_frequency > 0 (the sensor is off)")
        if self.analysis.smoothing_s is not None and "smoothing" in self.analysis.model_fields_set:
            raise ValueError("analysis.smoothing and analysis.smoothing_s are both given: give one")
        self._check_precision()
        return self

    def _check_precision(self):
        """Refuse, in one line, a scene whose numbers the kernels' precision cannot carry: a lambda/mu
        whose rounding of J - 1 is felt against mu (an explicit nu, or the nu that 'auto' needs at
        this speed), or a scale figure (lengths, masses, forces, energies, frequencies, the step)
        outside the float range less FLOAT_ROOM. Scale invariance holds inside that range."""
        prec = self.run.precision
        eps = UNIT_ROUNDOFF[prec]
        nu = self.ball.poissons_ratio
        if self.material.model != "spring":
            if isinstance(nu, float):
                lm = lambda_over_mu(nu)
                if lm * eps > MAX_PRESSURE_ROUNDING:
                    raise ValueError(
                        f"ball.poissons_ratio = {nu}: lambda/mu = {lm:.3g}, and {prec} rounds J - 1 to {eps:.2g}, a "
                        f"pressure error of {lm * eps:.2g} mu (above {MAX_PRESSURE_ROUNDING} mu); lower it or use "
                        "run.precision = 'float64'")
            else:
                v = self.velocity_nd
                P = (v / AUTO_MACH) ** 2
                nu_a = self.poissons_ratio
                # lambda/mu from P = rho c_d^2 / E = (lambda + 2 mu) / E, mu = E / (2 (1 + nu)):
                # exact where 1 - 2 nu has rounded away
                lm = max(lambda_over_mu(DEFAULT_POISSON_NEO_HOOKEAN), 2.0 * P * (1.0 + min(nu_a, 0.5)) - 2.0)
                if lm * eps > MAX_PRESSURE_ROUNDING or nu_a >= 0.5:
                    key = ("impact.velocity = %s m/s" % self.impact.velocity if self.impact.velocity is not None
                           else f"impact.velocity_ratio = {self.impact.velocity_ratio}")
                    raise ValueError(
                        f"{key} (V/Vc = {v:.4g}): ball.poissons_ratio = 'auto' would need lambda/mu = {lm:.3g} to "
                        f"keep V/c_d <= {AUTO_MACH}, and {prec} rounds J - 1 to {eps:.2g}, a pressure error of "
                        f"{lm * eps:.2g} mu (above {MAX_PRESSURE_ROUNDING} mu); give ball.poissons_ratio (the gel "
                        "then compresses) or use run.precision = 'float64'")
        lo, hi = FLOAT_RANGE[prec]
        lo, hi = lo * FLOAT_ROOM, hi / FLOAT_ROOM
        for what, value, unit in self.scale_figures():
            if not lo <= value <= hi:
                side = "below" if value < lo else "above"
                raise ValueError(
                    f"{what} = {value:.3g} {unit} is {side} what {prec} carries with room for products "
                    f"({lo:.2g} to {hi:.2g}), from ball.radius = {self.ball.radius} m, E = {self.youngs_modulus:.4g} Pa, "
                    f"rho = {self.density:.4g} kg/m^3, V = {self.velocity:.4g} m/s and lattice.resolution = "
                    f"{self.lattice.resolution}; give the ball other units"
                    + (" or use run.precision = 'float64'" if prec == "float32" else ""))

    def scale_figures(self) -> list[tuple[str, float, str]]:
        """(name, value, SI unit) of the magnitudes the kernels hold in the run's precision: lengths,
        a particle's volume, shape tensor K = sum w V xi (x) xi and its inverse, and mass, speeds, a particle's force and energy, the ball's energy,
        accelerations, the largest frequency^2 and the time step (each to within a factor of order
        one of what the build computes)."""
        E, rho, R = self.youngs_modulus, self.density, self.ball.radius
        h = self.lattice_spacing
        V = self.velocity
        nu = self.poissons_ratio          # below 0.5: _check_precision has refused the rest
        modulus = E * (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu))     # lambda + 2 mu [Pa]
        cd = math.sqrt(modulus / rho)
        M = 4.0 / 3.0 * math.pi * rho * R ** 3
        out = [("the radius R", R, "m"), ("the lattice spacing h", h, "m"), ("a particle's volume h^3", h ** 3, "m^3"),
               ("a particle's shape tensor h^5", h ** 5, "m^5"), ("its inverse h^-5", h ** -5, "m^-5"),
               ("a particle's mass rho h^3", rho * h ** 3, "kg"), ("the impact speed V", V, "m/s"),
               ("the dilatational wave speed c_d", cd, "m/s"), ("the P-wave modulus", modulus, "Pa"),
               ("a particle's force (lambda + 2 mu) h^2", modulus * h ** 2, "N"),
               ("a particle's energy (lambda + 2 mu) h^3", modulus * h ** 3, "J"),
               ("the kinetic energy M V^2", M * V ** 2, "J"),
               ("the acceleration c_d^2 / h", cd ** 2 / h, "m/s^2"),
               ("the largest frequency^2 (c_d / h)^2", (cd / h) ** 2, "1/s^2"),
               ("the time step h / c_d", h / cd, "s")]
        if self.gravity > 0:
            out.append(("a particle's weight rho h^3 g", rho * h ** 3 * self.gravity, "N"))
        return out

    # ---- construction ---------------------------------------------------------------------
    @classmethod
    def from_dict(cls, data: dict, source_text: str = "") -> "Scene":
        if not isinstance(data, dict):
            raise SceneError(f"scene must be a table of sections, got {type(data).__name__}")
        try:
            scene = cls.model_validate(data)
        except ValidationError as err:
            raise SceneError(_one_line(err, data)) from None
        scene.source_text = source_text
        return scene

    @classmethod
    def from_toml(cls, path: str | Path, overrides: list[str] | None = None) -> "Scene":
        """A scene file, or a shipped scene by the start of its name (``Scene.from_toml("fig2c")``),
        as the command line takes it."""
        from .shipped import resolve         # shipped.py imports this module

        path = resolve(str(path)) if not Path(path).exists() else Path(path)
        return cls.from_toml_text(read_scene_text(path), overrides, origin=str(path))

    @classmethod
    def from_toml_text(cls, text: str, overrides: list[str] | None = None, origin: str = "scene") -> "Scene":
        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as err:
            raise SceneError(f"{origin}: not valid TOML: {err}") from None
        notes: list[str] = []
        data = apply_overrides(data, overrides or [], notes)
        scene = cls.from_dict(data, source_text=text)
        scene._override_notes = notes
        return scene

    def with_overrides(self, overrides: list[str]) -> "Scene":
        data = apply_overrides(self.model_dump(exclude_none=True, exclude_unset=True), overrides)
        return Scene.from_dict(data, source_text=self.source_text)

    def to_dict(self) -> dict:
        """All values (defaults included) as plain data; ``Scene.from_dict`` rebuilds the same scene."""
        d = self.model_dump(exclude_none=True)
        if self.analysis.smoothing_s is not None:
            d["analysis"].pop("smoothing", None)
        return d

    def identity_dict(self) -> dict:
        """``to_dict`` less the keys that say how a run is carried out and leave F(t) alone but for
        float rounding (IDENTITY_FREE: run.threads): what a file name's hash, a sweep folder's
        identity and the reuse of a stored run compare."""
        d = self.to_dict()
        for key in IDENTITY_FREE:
            section, name = key.split(".")
            d.get(section, {}).pop(name, None)
        return d

    # ---- resolved physical parameters ------------------------------------------------------
    @property
    def youngs_modulus(self) -> float:
        return GELS[self.ball.gel].youngs_modulus if self.ball.gel else float(self.ball.youngs_modulus)

    @property
    def density(self) -> float:
        return GELS[self.ball.gel].density if self.ball.gel else float(self.ball.density)

    @property
    def poissons_ratio(self) -> float:
        """Resolved nu. ``"auto"`` (the neo-Hookean default) = max(0.499, nu_M), nu_M the ratio at
        which V/c_d = AUTO_MACH: it only ever raises nu, where the gel's compressibility would show."""
        nu = self.ball.poissons_ratio
        if isinstance(nu, float):
            return nu
        if self.material.model == "spring":
            return SPRING_POISSON
        return max(DEFAULT_POISSON_NEO_HOOKEAN, poisson_for_mach(self.velocity_nd, AUTO_MACH))

    @property
    def bond_loop(self) -> str:
        """Resolved run.bond_loop: 'auto' = 'pairs' on the CPU (serial: the scatter costs nothing),
        'gather' on CUDA (no atomic contention)."""
        b = self.run.bond_loop
        if b == "auto":
            return "pairs" if self.run.device == "cpu" else "gather"
        return b

    @property
    def threads(self) -> int:
        """Resolved run.threads: 'auto' = every core this process may use on the CPU, but at most one
        per PARTICLES_PER_THREAD of the estimated 4/3 pi resolution^3 particles (a smaller share
        costs more in hand-overs than it saves: gelparticles.threads); 1 on CUDA."""
        t = self.run.threads
        if t == "auto":
            if self.run.device != "cpu":
                return 1
            n = 4.0 / 3.0 * math.pi * self.lattice.resolution ** 3
            return max(1, min(len(available_cores()), int(n // PARTICLES_PER_THREAD)))
        return int(t)

    @property
    def stabilization(self) -> float:
        """Resolved material.stabilization G: 'auto' = STABILIZATION_AUTO of the point generator."""
        G = self.material.stabilization
        return STABILIZATION_AUTO[self.lattice.points] if G == "auto" else float(G)

    @property
    def loss_tangent(self) -> float:
        """Resolved material.loss_tangent: 'gel' = the tan(delta) Table I's gel states."""
        lt = self.material.loss_tangent
        return float(GELS[self.ball.gel].loss_tangent) if lt == "gel" else float(lt)

    @property
    def scales(self) -> Scales:
        return Scales(self.ball.radius, self.youngs_modulus, self.density)

    @property
    def velocity(self) -> float:
        """Impact speed V [m/s]."""
        if self.impact.velocity is not None:
            return float(self.impact.velocity)
        return float(self.impact.velocity_ratio) * self.scales.velocity

    @property
    def velocity_nd(self) -> float:
        return self.velocity / self.scales.velocity

    @property
    def smoothing_nd(self) -> float:
        """Moving-average window in tau_c."""
        if self.analysis.smoothing_s is not None:
            return self.analysis.smoothing_s / self.scales.time
        return self.analysis.smoothing

    @property
    def sensor_omega_nd(self) -> float:
        """Angular natural frequency of the force sensor times tau_c (0 = no sensor)."""
        return 2.0 * math.pi * self.analysis.sensor_frequency * self.scales.time

    @property
    def ground_stiffness(self) -> float:
        """Resolved ground.stiffness (in E): 'auto' = rho c_d^2 / E = (1 - nu) / ((1 + nu)(1 - 2 nu)),
        the P-wave modulus lambda + 2 mu of the gel in E (167 at nu = 0.499; 1.2 for the spring
        lattice's nu = 1/4). A softer ground adds a contact layer of compliance ~ h/E under the
        surface particles, whose spurious mode (period ~ 7-9 h/Vc) rings through F(t);
        this one is no softer than the gel's own lattice, so it costs no time
        step of its own."""
        if self.ground.stiffness != "auto":
            return float(self.ground.stiffness)
        cd, _ = wave_speeds(self.youngs_modulus, self.density, self.poissons_ratio)
        return self.density * cd * cd / self.youngs_modulus

    @property
    def lattice_spacing(self) -> float:
        """h = R / resolution [m]."""
        return self.ball.radius / self.lattice.resolution

    def resolved(self) -> dict[str, Any]:
        """Resolved SI parameters and scales (for --dry-run, result files and summaries)."""
        sc = self.scales
        lam, mu = lame_parameters(self.youngs_modulus, self.poissons_ratio)
        cd, cs = wave_speeds(self.youngs_modulus, self.density, self.poissons_ratio)
        return {
            "radius": self.ball.radius, "youngs_modulus": self.youngs_modulus,
            "density": self.density, "poissons_ratio": self.poissons_ratio,
            "shear_modulus": mu, "lame_lambda": lam, "velocity": self.velocity,
            "velocity_nd": self.velocity_nd, "Vc": sc.velocity, "Fc": sc.force, "tau_c": sc.time,
            "mass": sc.mass, "dilatational_wave_speed": cd, "shear_wave_speed": cs,
            "velocity_over_wave_speed": self.velocity / cd, "lattice_spacing": self.lattice_spacing,
            "smoothing_nd": self.smoothing_nd, "gel": self.ball.gel or "",
            "ground_stiffness_resolved": self.ground_stiffness, "stabilization": self.stabilization, "bond_loop": self.bond_loop,
            "threads": self.threads,
        }


def _format_value(v: Any) -> str:
    return repr(v) if isinstance(v, str) else str(v)


def _lookup(data: Any, loc: tuple) -> Any:
    for k in loc:
        if isinstance(data, dict) and k in data:
            data = data[k]
        else:
            return None
    return data


def _is_type_tag(part: str) -> bool:
    return part in ("float", "int", "str", "bool") or part.startswith(("literal[", "function-"))


def _one_line(err: ValidationError, data: dict) -> str:
    errors = err.errors(include_url=False)
    e = errors[0]
    loc = tuple(str(x) for x in e.get("loc", ()) if not _is_type_tag(str(x)))
    # a union (e.g. a number or 'auto'): report every alternative of the same key at once
    same = [x for x in errors if tuple(str(p) for p in x.get("loc", ()) if not _is_type_tag(str(p))) == loc]
    if len(same) > 1:
        value = _lookup(data, loc)
        alts = " or ".join(str(x.get("msg", "")).replace("Input should be ", "") for x in same)
        return f"{'.'.join(loc)} = {_format_value(value)}: must be {alts}"
    key = ".".join(loc)
    typ = e.get("type", "")
    if typ == "extra_forbidden":
        parent = Scene
        for part in loc[:-1]:
            ann = parent.model_fields.get(part)
            parent = ann.annotation if ann is not None else None
            if not (isinstance(parent, type) and issubclass(parent, BaseModel)):
                parent = None
                break
        allowed = ", ".join(k for k in parent.model_fields if k != "source_text") if parent else "?"
        return f"{key} = {_format_value(e.get('input'))}: unknown key (allowed here: {allowed})"
    if typ == "value_error":
        msg = str(e.get("msg", "")).removeprefix("Value error, ")
        return msg
    value = _lookup(data, loc) if loc else e.get("input")
    if loc == ("name",) and typ == "string_pattern_mismatch":
        return f"name = {_format_value(value)}: {NAME_RULE}"
    msg = str(e.get("msg", "invalid"))
    if typ == "literal_error":
        msg = msg.replace("Input should be", "allowed:")
    else:
        msg = msg.replace("Input should be", "must be")
    return f"{key} = {_format_value(value)}: {msg}"


def parse_override(item: str) -> tuple[list[str], Any]:
    """``key.path=value`` -> (["key", "path"], value), value parsed as a TOML value (a bare word
    that is not valid TOML is taken as a string)."""
    if "=" not in item:
        raise SceneError(f"--set {item!r}: expected key.path=value")
    key, raw = item.split("=", 1)
    key = key.strip()
    if not key or any(not p for p in key.split(".")):
        raise SceneError(f"--set {item!r}: empty key")
    raw = raw.strip()
    try:
        value = tomllib.loads(f"v = {raw}")["v"]
    except tomllib.TOMLDecodeError:
        if raw and all(c.isalnum() or c in "-_:" for c in raw):
            value = raw
        else:
            raise SceneError(f"--set {key} = {raw!r}: not a TOML value") from None
    return key.split("."), value


def apply_overrides(data: dict, overrides: list[str], notes: list | None = None) -> dict:
    """Return a copy of ``data`` with each ``key.path=value`` applied. An override of one of a pair
    of exclusive keys (``ball.gel`` against ``ball.youngs_modulus`` and ``ball.density``, ...)
    replaces the other; ``notes`` (a list) receives one line for each key so replaced."""
    data = copy.deepcopy(data)
    for item in overrides:
        path, value = parse_override(item)
        node = data
        for part in path[:-1]:
            nxt = node.setdefault(part, {})
            if not isinstance(nxt, dict):
                raise SceneError(f"--set {'.'.join(path)}: {part} is a value, not a section")
            node = nxt
        node[path[-1]] = value
        # an override of one of a pair of exclusive keys replaces the other
        _EXCL = {("ball", "youngs_modulus"): [("ball", "gel")], ("ball", "density"): [("ball", "gel")],
                 ("ball", "gel"): [("ball", "youngs_modulus"), ("ball", "density")],
                 ("impact", "velocity"): [("impact", "velocity_ratio")],
                 ("impact", "velocity_ratio"): [("impact", "velocity")],
                 ("analysis", "smoothing"): [("analysis", "smoothing_s")],
                 ("analysis", "smoothing_s"): [("analysis", "smoothing")]}
        for sec, k in _EXCL.get(tuple(path), []):
            if isinstance(data.get(sec), dict) and k in data[sec]:
                old = data[sec].pop(k)
                if notes is not None:
                    notes.append(f"--set {'.'.join(path)} replaces the scene's {sec}.{k} = {_format_value(old)}")
    return data


if __name__ == "__main__":  # python -m gelparticles.scene: the key reference of docs/scene-keys.md
    print(scene_key_reference(), end="")
