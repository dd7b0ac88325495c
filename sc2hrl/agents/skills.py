"""Skills: the options an HDRLN controller chooses besides (or instead of) primitive actions.

One interface for all of them. A skill acts from the env's step ``info`` (the raw feature screen
``info["screen"]`` and the army's position ``info["army_xy"]``) and answers "function F at
pixel (x, y)"; the hierarchical agent turns that into an index of the env's
:class:`~sc2hrl.envs.target_actions.TargetActions`. A skill terminates when its objective is no
longer on screen (beacon taken, no shards left in view, no enemies left) or after ``max_steps``
steps, whichever comes first.

- :class:`PolicySkill`: a frozen Q network with its own observation reduction and action space
  (a DQN trained on a minigame, loaded from its run directory; or one head of a distilled
  multi-skill network): the DSN array and the distilled network of Tessler et al. (2016). A run
  trained with ``action_space.per_unit=true`` commands one own unit per step, the units taking
  turns: its observation gains the turn channels of ``info["unit_xy"]`` and its commands go to that
  unit alone (``(function, pixel, True)``; the env needs ``action_space.unit_commands=true``).
- :class:`ScriptedSkill`: straight to the objective's goal (the beacon, the nearest shard, the
  weakest enemy).
- :class:`PrimitiveSkill`: one primitive action of an action space, for exactly one step.

On a toy problem (one normalised 3-action space, no screen) options answer an index of the env's
own actions instead: :class:`VectorPolicySkill` (a frozen Q network of a toy run, or a head of a
student distilled from toy teachers, acting on the env's observation vector for ``max_steps``
steps) and :class:`ActionSkill` (one env action for one step).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
import torch

from sc2hrl.agents.base import epsilon_greedy
from sc2hrl.engine.functions import SCREEN_FUNCTIONS
from sc2hrl.envs import objectives
from sc2hrl.envs.action_spaces import ActionSpace, CompassActions
from sc2hrl.envs.observations import Observation

# (pysc2 function id, screen pixel[, True: to the unit in turn alone]); toy problems: an env action index
Command = tuple[int, tuple[int, int]] | tuple[int, tuple[int, int], bool]
COMPASS_NAMES = ("up", "right", "down", "left", "up_right", "down_right", "down_left", "up_left")


class Skill:
    """Base: ``act_batch(infos) -> [Command | None]`` and ``terminated(info, steps) -> bool``.

    Args:
        name: shown in logs (``options/choice_<name>``).
        objective: ``beacon``, ``shards``, ``enemies`` or None (never ends on its own).
        max_steps: the most env steps one execution lasts (k of the skill transition).
    """

    def __init__(self, name: str, objective: str | None = None, max_steps: int = 40):
        if max_steps < 1:
            raise ValueError(f"agent.skills.max_steps must be >= 1, got {max_steps}")
        self.name = str(name)
        self.objective = None if objective is None else objectives.check(objective)
        self.max_steps = int(max_steps)

    def terminated(self, info: dict, steps: int) -> bool:
        """True once the skill has run ``max_steps`` steps or its objective left the screen."""
        if steps >= self.max_steps:
            return True
        return self.objective is not None and not objectives.present(info["screen"], self.objective)

    def available(self, info: dict) -> bool:
        """Whether starting the skill here makes sense (its objective is on screen)."""
        return self.objective is None or objectives.present(info["screen"], self.objective)

    def act(self, info: dict) -> Command | None:
        """One command for one env's info (None: stay where the army is)."""
        return self.act_batch([info])[0]

    reads_obs = False  # True: act_batch(infos, obs) also takes the env's observation rows (toy skills)
    commands_units = False  # True: its commands go to the unit in turn alone (action_space.unit_commands)

    def act_batch(self, infos: Sequence[dict]) -> list[Command | None]:
        """One command per env, from its info."""
        raise NotImplementedError


class PolicySkill(Skill):
    """A frozen Q function acting greedily (or epsilon-greedily) on its own observation.

    Args:
        observation: the observation part the network was trained on (bound to the screen).
        actions: the action space part it was trained with (bound to the screen).
        q_values: ``obs batch (float tensor) -> Q (batch, actions.n)``, already frozen.
        epsilon: probability of a uniformly random action of ``actions``.
        marks: a per-unit run's :class:`~sc2hrl.envs.channels.TurnMarks` (None: the skill commands
            the whole army): its observation ends with the channels of the unit in turn
            (``info["unit_xy"]``, ``info["others_xy"]``), its commands go to that unit alone.
    """

    def __init__(self, name: str, observation: Observation, actions: ActionSpace,
                 q_values: Callable[[torch.Tensor], torch.Tensor], objective: str | None = None,
                 max_steps: int = 40, epsilon: float = 0.0, device: str | torch.device = "cpu", seed: int = 0,
                 marks=None):
        super().__init__(name, objective, max_steps)
        self.observation, self.actions, self.q_values = observation, actions, q_values
        self.marks = marks
        self.commands_units = marks is not None
        self.epsilon = float(epsilon)
        self.device = torch.device(device)
        self.rng = np.random.default_rng(seed)

    @torch.no_grad()
    def greedy(self, obs: np.ndarray) -> np.ndarray:
        return self.q_values(torch.as_tensor(obs, device=self.device).float()).argmax(dim=1).cpu().numpy()

    def choose(self, obs: np.ndarray) -> np.ndarray:
        """Indices of ``actions`` for a batch of this skill's observations."""
        return epsilon_greedy(self.rng, self.greedy, obs, self.epsilon, self.actions.n)

    def _obs(self, info: dict) -> np.ndarray:
        obs = self.observation({"feature_screen": info["screen"]})
        if self.marks is None:
            return obs
        if "unit_xy" not in info:
            raise ValueError(f"skill {self.name} commands one unit at a time: its env needs "
                             "action_space.unit_commands=true (infos with unit_xy)")
        return np.concatenate([obs, self.marks(info["unit_xy"], info.get("others_xy", ()))], axis=0)

    def act_batch(self, infos):
        obs = np.stack([self._obs(info) for info in infos])
        out: list[Command | None] = []
        for info, index in zip(infos, self.choose(obs)):
            origin = info.get("unit_xy") if self.commands_units else info.get("army_xy")
            target = self.actions.target(int(index), origin, None,
                                         info["screen"] if self.actions.needs_screen else None)
            if target is None:
                out.append(None)
            elif self.commands_units:
                out.append((self.actions.function_of(int(index)), target, True))
            else:
                out.append((self.actions.function_of(int(index)), target))
        return out


class ScriptedSkill(Skill):
    """Straight to :func:`sc2hrl.envs.objectives.goal` with ``function`` (default: Attack_screen
    against enemies, Move_screen otherwise)."""

    def __init__(self, objective: str, max_steps: int = 40, function: str | None = None, geometry=None):
        objective = objectives.check(objective)
        super().__init__(f"scripted_{objective}", objective, max_steps)
        function = function or ("Attack_screen" if objective == "enemies" else "Move_screen")
        if function not in SCREEN_FUNCTIONS:
            raise ValueError(f"agent.skills.function: unknown {function!r}, choose one of {sorted(SCREEN_FUNCTIONS)}")
        self.function_id = SCREEN_FUNCTIONS[function]
        self.geometry = geometry

    def act_batch(self, infos):
        out: list[Command | None] = []
        for info in infos:
            goal = objectives.goal(info["screen"], self.objective, info.get("army_xy"))
            out.append(None if goal is None else (self.function_id, self.geometry.clamp(*goal)))
        return out


class PrimitiveSkill(Skill):
    """Action ``index`` of ``actions`` (a compass move, say) for exactly one step."""

    def __init__(self, actions: ActionSpace, index: int, name: str | None = None):
        super().__init__(name or f"primitive_{index}", None, 1)
        self.actions, self.index = actions, int(index)

    def act_batch(self, infos):
        out: list[Command | None] = []
        for info in infos:
            target = self.actions.target(self.index, info.get("army_xy"))
            out.append(None if target is None else (self.actions.function_of(self.index), target))
        return out


class VectorPolicySkill(Skill):
    """A frozen Q function of a toy problem acting on the env's own observation vector for
    ``max_steps`` steps; its commands are env action indices (the shared normalised actions)."""

    reads_obs = True

    def __init__(self, name: str, q_values: Callable[[torch.Tensor], torch.Tensor], n_actions: int,
                 max_steps: int = 40, epsilon: float = 0.0, device: str | torch.device = "cpu", seed: int = 0):
        super().__init__(name, None, max_steps)
        self.q_values, self.n_actions, self.epsilon = q_values, int(n_actions), float(epsilon)
        self.device = torch.device(device)
        self.rng = np.random.default_rng(seed)

    @torch.no_grad()
    def greedy(self, obs: np.ndarray) -> np.ndarray:
        return self.q_values(torch.as_tensor(obs, device=self.device).float()).argmax(dim=1).cpu().numpy()

    def act_batch(self, infos, obs=None):
        if obs is None:
            raise ValueError(f"skill {self.name} acts on the env's observations: act_batch(infos, obs)")
        return [int(a) for a in epsilon_greedy(self.rng, self.greedy, np.asarray(obs), self.epsilon, self.n_actions)]


class ActionSkill(Skill):
    """Env action ``index`` for exactly one step (a toy problem's primitive option)."""

    def __init__(self, index: int, name: str | None = None):
        super().__init__(name or f"action_{index}", None, 1)
        self.index = int(index)

    def act_batch(self, infos):
        return [self.index] * len(infos)


def primitive_options(geometry, directions: int = 4, length: float = 8.0,
                      function: str = "Attack_screen") -> list[Skill]:
    """``directions`` compass moves of ``length`` pixels with ``function`` as one-step options
    (``agent.primitives``; 0 directions: none)."""
    if directions == 0:
        return []
    part = CompassActions(length, function, directions).bind(geometry)
    return [PrimitiveSkill(part, i, f"move_{COMPASS_NAMES[i]}") for i in range(part.n)]
