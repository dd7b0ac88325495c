"""The HDRLN agent (Tessler et al. 2016): a DQN controller over primitive actions and skills.

The controller is a plain :class:`~sc2hrl.agents.dqn.DQNAgent` whose actions are *options*
(:mod:`sc2hrl.agents.skills`): primitive actions last one step, a skill keeps control of its env
until it terminates. For every finished option the controller stores one skill transition
``(s_t, o, R = sum_{i<k} gamma^i r_{t+i}, s_{t+k}, k, done)`` in its replay (the Skill Experience
Replay) and learns with the SMDP target ``R + gamma^k max_o' Q_target(s_{t+k}, o')``
(``DQNPolicy.td_target`` with the stored ``k``); a primitive action is the case ``k = 1``.

Options act through the env's :class:`~sc2hrl.envs.target_actions.TargetActions`: each
returns "function at pixel", which becomes an index of that space. On a toy problem (no screen)
the options are the env's own actions and frozen toy-problem Q networks (toy runs or heads of a
student distilled from them), and each answers an index of the env's actions directly. Per env stream the agent
remembers the running option, its start observation, its discounted return and its length;
training and evaluation keep separate stream states, so a periodic evaluation never cuts into
the options running in the training envs.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from sc2hrl.agents.base import AgentSpec, epsilon_greedy
from sc2hrl.agents.dqn import DQNAgent
from sc2hrl.agents.skills import ActionSkill, Skill, primitive_options
from sc2hrl.envs.target_actions import TargetActions


@dataclass
class _Running:
    """The option running in one env stream."""

    option: int
    start_obs: np.ndarray
    ret: float = 0.0  # sum_i gamma^i r_i so far
    k: int = 0  # env steps observed (training)
    acted: int = 0  # env steps acted (training and testing)


def _allowed(avail: np.ndarray) -> np.ndarray:
    """The options that may start per row (``avail``); a row with none allows all."""
    allowed = avail.copy()
    allowed[~allowed.any(axis=1)] = True
    return allowed


class HDRLNAgent:
    """A controller choosing among ``options``; skills run until they terminate.

    Args:
        controller: a DQN agent over ``len(options)`` actions (its replay holds skill
            transitions; its ``n_step`` must be 1: the options already span k steps).
        options: primitive actions and skills, in the controller's action order.
        env_actions: the env's action space part, which every option's command is mapped into
            (None on a toy problem: the options answer env action indices).
        num_envs: the training env streams.
        initiation_sets: a skill may start only where its objective is on screen (greedy and
            random choices, and the TD target's max over the options of ``s'``).
        explore_initiation: only the random choices are drawn from the options that may start
            (a skill where its objective is on screen, a primitive anywhere); greedy choices and
            targets stay free.
        clip_rewards: each env reward enters the controller's return clipped to [-1, 1] (DQN's
            Atari clipping: a roach's +10 counts as a beacon's +1); the game's score is unchanged.
        deliberation_cost: subtracted from each stored option return, once per decision (Harb et
            al. 2018, "When Waiting is Not an Option"): a skill that runs k steps pays it once, k
            primitive moves pay it k times, so the controller is taught to prefer the options that
            run; the game's score is unchanged.
    """

    needs_infos = True  # options act from the env's info (raw screen, army position)

    def __init__(self, controller: DQNAgent, options: Sequence[Skill], env_actions: TargetActions | None,
                 num_envs: int = 1, initiation_sets: bool = False, explore_initiation: bool = False,
                 clip_rewards: bool = False, deliberation_cost: float = 0.0):
        if controller.n_step != 1:
            raise ValueError("agent.n_step must be 1 for agent=hdrln: skill transitions already span k steps")
        if controller.n_actions != len(options):
            raise ValueError(f"the controller has {controller.n_actions} actions for {len(options)} options")
        if env_actions is not None and not isinstance(env_actions, TargetActions):
            raise ValueError("agent=hdrln needs action_space=targets (its options act at any pixel), got "
                             f"{type(env_actions).__name__}")
        per_unit = [o.name for o in options if o.commands_units]
        if per_unit and not (env_actions is not None and env_actions.unit_commands):
            raise ValueError(f"skills {per_unit} command one unit at a time (trained with action_space.per_unit=true): "
                             "set action_space.unit_commands=true (and env.use_feature_units=true without env.batched)")
        self.controller = controller
        self.options = list(options)
        self.env_actions = env_actions
        self.gamma = controller.policy.gamma  # the SMDP return's discount is the controller's
        self.num_envs = int(num_envs)
        self.initiation_sets = bool(initiation_sets)
        self.explore_initiation = bool(explore_initiation)
        self.clip_rewards = bool(clip_rewards)
        if not deliberation_cost >= 0:
            raise ValueError(f"agent.deliberation_cost must be >= 0, got {deliberation_cost}")
        self.deliberation_cost = float(deliberation_cost)
        self._streams: dict[bool, dict[int, _Running]] = {True: {}, False: {}}  # by learning mode
        self._test_epsilon, self._test_rng = 0.0, np.random.default_rng(0)  # see with_test_epsilon
        self._chosen = np.zeros(len(self.options), dtype=np.int64)
        self._present = np.zeros(len(self.options), dtype=np.int64)  # decisions at which it could start
        self._chosen_present = np.zeros(len(self.options), dtype=np.int64)  # its choices where it could
        self._length_sum = np.zeros(len(self.options))
        self._finished = np.zeros(len(self.options), dtype=np.int64)

    @classmethod
    def from_spec(cls, spec: AgentSpec, skills: Callable[..., list[Skill]], primitives: Mapping,
                  policy: Callable, epsilon: Callable[[int], float], replay: Callable | None = None,
                  n_step: int = 1, initiation_sets: bool = False, explore_initiation: bool = False,
                  clip_rewards: bool = False, deliberation_cost: float = 0.0, **hyperparameters) -> HDRLNAgent:
        """Options (``primitives``: compass moves; ``skills``: the ``agent.skills`` partial, given the
        env's screen geometry), then a DQN controller over them built by
        :meth:`DQNAgent.from_spec` with the same hyperparameters as ``agent=dqn``."""
        spec.refuse_action_mask("hdrln")
        if spec.env is None:
            raise ValueError("agent=hdrln needs its env in the AgentSpec (its options read each env's screen)")
        base = spec.env.unwrapped  # a MinigameEnv, the batched core (env.batched=true) or a toy problem
        if hasattr(base, "geometry"):
            if not getattr(base, "info_screen", False):
                raise ValueError("agent=hdrln needs env.info_screen=true (its skills read the raw screen from each info)")
            options, env_actions = primitive_options(base.geometry, **dict(primitives)), base.actions
            options += list(skills(geometry=base.geometry, device=spec.device, seed=spec.seed))
        else:  # a toy problem: the env's own actions are the primitives, skills act on its vectors
            if len(spec.obs_shape) != 1:
                raise ValueError(f"agent=hdrln needs a minigame or a toy problem, got {type(base).__name__} "
                                 f"with observations of shape {list(spec.obs_shape)}")
            options = [ActionSkill(i) for i in range(spec.n_actions)] if dict(primitives).get("directions") else []
            env_id = getattr(getattr(spec.env, "spec", None), "id", None)
            options += list(skills(geometry=None, toy=(spec.obs_shape, spec.n_actions, env_id), device=spec.device,
                                   seed=spec.seed))
            env_actions = None
        if not options:
            raise ValueError("agent=hdrln has no options: set agent.primitives.directions or agent.skills")
        controller = DQNAgent.from_spec(spec.replace(n_actions=len(options), expert=None), policy, epsilon,
                                        replay, n_step, **hyperparameters)
        return cls(controller, options, env_actions, num_envs=spec.num_envs, initiation_sets=initiation_sets,
                   explore_initiation=explore_initiation, clip_rewards=clip_rewards,
                   deliberation_cost=deliberation_cost)

    # -- the controller's counters, modes and state ---------------------------------------
    steps = property(lambda self: self.controller.steps)
    episodes = property(lambda self: self.controller.episodes)
    learning = property(lambda self: self.controller.learning)

    @property
    def option_names(self) -> list[str]:
        return [o.name for o in self.options]

    def train(self) -> HDRLNAgent:
        self.controller.train()
        return self

    def eval(self) -> HDRLNAgent:
        self.controller.eval()
        return self

    def end_episode(self) -> None:
        self.controller.end_episode()


    def get_state(self, with_replay: bool = False) -> dict:
        return {"steps": self.steps, "episodes": self.episodes, "options": self.option_names,
                "controller": self.controller.get_state(with_replay)}

    def set_state(self, state: dict) -> None:
        if state.get("options", self.option_names) != self.option_names:
            raise ValueError(f"checkpoint options {state['options']} differ from this agent's {self.option_names}")
        self.controller.set_state(state["controller"])

    def pop_stats(self) -> dict[str, float]:
        """The controller's scalars and, per option since the last call, the share of the
        controller's choices and the mean length of its finished executions
        (``options/choice_<name>``, ``options/length_<name>``); for a skill with an objective also
        the share of decisions at which its objective was on screen (``options/present_<name>``)
        and the share of its own choices made there (``options/chosen_present_<name>``): a
        controller that chooses skills where they apply has the latter near 1 even where the
        former is well below."""
        total = self._chosen.sum()
        out: dict[str, float] = self.controller.pop_stats()
        for i, (name, option) in enumerate(zip(self.option_names, self.options)):
            if total:
                out[f"options/choice_{name}"] = float(self._chosen[i] / total)
                if getattr(option, "objective", None) is not None:
                    out[f"options/present_{name}"] = float(self._present[i] / total)
                    if self._chosen[i]:
                        out[f"options/chosen_present_{name}"] = float(self._chosen_present[i] / self._chosen[i])
            if self._finished[i]:
                out[f"options/length_{name}"] = float(self._length_sum[i] / self._finished[i])
        for counter in (self._chosen, self._present, self._chosen_present, self._finished):
            counter[:] = 0
        self._length_sum[:] = 0.0
        return out

    # -- acting ---------------------------------------------------------------------------
    def reset_streams(self, streams) -> None:
        """New episodes begin in these streams: forget their running options (test mode; in
        training the finished episode's option was already stored by :meth:`observe_batch`)."""
        table = self._streams[self.learning]
        for s in streams:
            table.pop(int(s), None)

    def running(self, stream: int = 0) -> str | None:
        """Name of the option running in ``stream`` (None: the controller chooses next)."""
        run = self._streams[self.learning].get(int(stream))
        return None if run is None else self.options[run.option].name

    def with_test_epsilon(self, epsilon: float, seed: int = 0) -> HDRLNAgent:
        """Testing mode's exploration at the controller's decisions (``evaluate.py epsilon=``): a
        uniform option (among those that may start, with initiation sets) with probability
        ``epsilon`` per decision, as in the training episodes; a running skill is never interrupted.
        A uniform env action in place of the skill's own (``TestEpsilon``, what flat agents get)
        would be another protocol: it perturbs the skills, not the choice among them."""
        if not 0.0 <= float(epsilon) <= 1.0:
            raise ValueError(f"epsilon must be in [0, 1], got {epsilon}")
        self._test_epsilon, self._test_rng = float(epsilon), np.random.default_rng([int(seed), 7])
        return self

    def _choose(self, obs, masks, explore) -> np.ndarray:
        """The controller's options for these rows: its own epsilon-greedy while learning, greedy
        (or with the test epsilon of :meth:`with_test_epsilon`) in testing mode."""
        if self.learning or self._test_epsilon <= 0.0:
            return self.controller.act_batch(obs, masks=masks, explore_masks=explore)
        return epsilon_greedy(self._test_rng, lambda x: self.controller.act_batch(x, masks=masks), obs,
                              self._test_epsilon, len(self.options), masks)

    def act(self, obs, info: dict | None = None) -> int:
        """One env action for one observation and its info (stream 0)."""
        return int(self.act_batch(np.asarray(obs)[None], [info] if info is not None else None)[0])

    def act_batch(self, obs, infos: list[dict] | None = None, streams=None) -> np.ndarray:
        """One env action per row: the running option's, or a new option's after the
        controller chose one (epsilon-greedily while learning, greedily in testing mode)."""
        if infos is None:
            raise ValueError("HDRLNAgent.act_batch needs the env infos (the options act from them)")
        obs = np.asarray(obs)
        streams = list(range(len(obs))) if streams is None else [int(s) for s in streams]
        table = self._streams[self.learning]
        ending = {row for row, s in enumerate(streams)
                  if (run := table.get(s)) is not None and self.options[run.option].terminated(infos[row], run.acted)}
        free = [row for row, s in enumerate(streams) if s not in table or row in ending]
        avail = self._available([infos[r] for r in free]) if free and (self.learning or self.initiation_sets) else None
        masks = self._initiation(avail)
        for i, row in enumerate(free):
            if row in ending:  # the next state's initiation sets bound the target's max (None: all options)
                self._finish(streams[row], obs[row], terminated=False, next_mask=None if masks is None else masks[i])
        if free:  # initiation sets bound exploration already; explore_initiation bounds it alone
            explore = _allowed(avail) if self.explore_initiation and masks is None and avail is not None else None
            chosen = self._choose(obs[free], masks, explore)
            for i, (row, option) in enumerate(zip(free, chosen)):
                table[streams[row]] = _Running(int(option), obs[row].copy())
                if self.learning:
                    self._chosen[int(option)] += 1
                    self._present += avail[i]
                    self._chosen_present[int(option)] += avail[i, int(option)]
        actions = np.zeros(len(obs), dtype=np.int64)
        by_option: dict[int, list[int]] = {}
        for row, s in enumerate(streams):
            by_option.setdefault(table[s].option, []).append(row)
        for option, rows in by_option.items():  # one batched forward pass per skill network
            skill = self.options[option]
            rows_info = [infos[r] for r in rows]
            commands = skill.act_batch(rows_info, obs[rows]) if skill.reads_obs else skill.act_batch(rows_info)
            for r, command in zip(rows, commands):
                actions[r] = self._index(command, infos[r])
                table[streams[r]].acted += 1
        return actions

    def _available(self, infos: list[dict]) -> np.ndarray:
        """(rows, options): which options could start in each env (:meth:`Skill.available`: a
        skill's objective on screen; a primitive move always)."""
        return np.array([[option.available(info) for option in self.options] for info in infos], bool)

    def _initiation(self, avail: np.ndarray | None) -> np.ndarray | None:
        """With ``initiation_sets``: the options that may start in each env (``avail``); a row
        with none allows all."""
        return _allowed(avail) if self.initiation_sets and avail is not None else None

    def _index(self, command, info) -> int:
        """The env action of a command; without one (no goal, no army): move to where the army is."""
        if self.env_actions is None:  # a toy problem: the command is the env action
            return int(command)
        if command is None:
            army = info.get("army_xy")
            return self.env_actions.index_of(self.env_actions.function_ids[0], army if army is not None else (0, 0))
        function_id, pixel, *unit = command
        return self.env_actions.index_of(function_id, pixel, unit=bool(unit and unit[0]))

    # -- learning -------------------------------------------------------------------------
    def observe_batch(self, obs, actions, rewards, next_obs, terminated, truncated=None) -> None:
        """Add each env's reward to its running option; store the options that ended with the
        episode; count the env steps (the controller optimises on its schedule)."""
        if not self.learning:
            return
        if self.controller.policy.replay is None:
            raise RuntimeError("this agent was built for acting only (no replay): it cannot learn")
        truncated = np.zeros(len(actions), bool) if truncated is None else np.asarray(truncated)
        table = self._streams[True]
        for s in range(len(actions)):
            run = table[s]
            reward = float(rewards[s])
            if self.clip_rewards:
                reward = min(1.0, max(-1.0, reward))
            run.ret += self.gamma ** run.k * reward
            run.k += 1
            if terminated[s] or truncated[s]:
                self._finish(s, next_obs[s], terminated=bool(terminated[s]))
        self.controller.advance(len(actions))

    def _finish(self, stream: int, obs_now, terminated: bool, next_mask=None) -> None:
        """End the option running in ``stream`` at observation ``obs_now``; store its transition
        ``(s, o, R, s', k, terminated)`` when learning (a truncation bootstraps: not terminated;
        ``next_mask``: the options that may start at ``obs_now``, with ``initiation_sets``; an
        option ended by the episode's end stores none: its target either does not bootstrap or,
        after a time limit, maximises over every option, since no info of ``s'`` is seen)."""
        run = self._streams[self.learning].pop(stream)
        if self.learning and run.k > 0:
            # the decision's cost falls at its first step: undiscounted, once per option
            self.controller.store(run.start_obs, run.option, run.ret - self.deliberation_cost, obs_now, terminated,
                                  run.k, stream=stream, next_mask=next_mask)
            self._length_sum[run.option] += run.k
            self._finished[run.option] += 1
