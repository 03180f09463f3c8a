"""Type stubs of the Python package ``boustro`` (the extension ``boustro._boustro``).

Cells are ``(row, col)`` with row 0 the top of the map; grids are 2-D ``bool`` or
``uint8`` arrays, ``True`` (nonzero) for a free cell. Errors are ``ValueError``,
``OSError`` (and its subclasses) or ``TypeError`` with the command line's messages.
"""

from __future__ import annotations

import os
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str
DEFAULT_PLANNER: str
DEFAULT_MAX_CELLS: int

Cell = Union[Tuple[int, int], Sequence[int], str]
GridLike = Union["Map", npt.NDArray[np.bool_], npt.NDArray[np.uint8]]
ZoneLike = Union[npt.NDArray[np.bool_], npt.NDArray[np.uint8], str, os.PathLike]

class Map:
    """A map ready to plan on: the grid as read (the fine grid), the reduction to the tool's
    size, and the map frame of both.

    Made by :func:`boustro.load_map` (every format the command line reads) or
    :meth:`Map.from_array`. ``Map.grid`` is the grid planned on (after ``tool_size`` /
    ``tool_cells`` / ``inflate``): a ``(rows, cols)`` bool array, ``True`` for a free cell,
    row 0 the top of the map. Maps can be pickled (for Dask and multiprocessing).
    """

    @staticmethod
    def from_array(
        grid: Union[npt.NDArray[np.bool_], npt.NDArray[np.uint8]],
        resolution: Optional[float] = None,
        origin: Optional[Tuple[float, float, float]] = None,
    ) -> Map:
        """A map from a 2-D bool or uint8 array (``True`` or nonzero: a free cell; row 0 is
        the top of the map), optionally with a map frame: ``resolution`` in metres per
        cell and ``origin = (x, y, yaw)`` of the lower-left corner (default ``(0, 0, 0)``).
        With a frame, plans on it have map-frame waypoints and accept GeoJSON zones.
        """
    @property
    def grid(self) -> npt.NDArray[np.bool_]:
        """The grid planned on, ``(rows, cols)`` bool, ``True`` for a free cell (a new array
        each time).
        """
    @property
    def fine_grid(self) -> npt.NDArray[np.bool_]:
        """The grid as read, before ``tool_size`` / ``tool_cells`` / ``inflate`` (the same as
        ``grid`` without them).
        """
    @property
    def shape(self) -> Tuple[int, int]:
        """``(rows, cols)`` of the grid planned on."""
    @property
    def resolution(self) -> Optional[float]:
        """Metres per planned cell, or ``None`` without a map frame."""
    @property
    def origin(self) -> Optional[Tuple[float, float, float]]:
        """``(x, y, yaw)`` of the planned grid's lower-left corner in the map frame (metres,
        radians), or ``None`` without a frame.
        """
    @property
    def format(self) -> str:
        """The format read: ``"ROS map_server"``, ``"image"``, ``"Moving AI"``, ``"ASCII"``,
        or ``"array"`` for :meth:`Map.from_array`.
        """
    @property
    def path(self) -> Optional[str]:
        """The path as given to :func:`load_map` (``None`` for an array)."""
    @property
    def map_file(self) -> Optional[str]:
        """The path made absolute, as the JSON's ``map_file`` (``None`` for an array)."""
    @property
    def tool_cells(self) -> Optional[int]:
        """Map cells per planned cell along each side (``None`` without a reduction)."""
    @property
    def uncoverable(self) -> Optional[int]:
        """Free map cells (before inflation) that lie in no free planned cell: the area the
        tool can never sweep (``None`` without a reduction).
        """
    @property
    def counts(self) -> Dict[str, int]:
        """The cells as read: ``{"free": n, "occupied": n, "unknown": n}`` (unknown cells
        of a ROS map or transparent pixels, already made free or blocked by ``unknown=``).
        """
    @property
    def free_cells(self) -> int:
        """Free cells of the grid planned on."""
    def cell_centre(self, cell: Cell) -> Tuple[float, float]:
        """The map-frame centre ``(x, y)`` in metres of the planned cell ``(row, col)``.
        Raises ``ValueError`` without a frame or for a cell outside the grid.
        """
    def cell_at(self, x: float, y: float) -> Optional[Tuple[int, int]]:
        """The planned cell ``(row, col)`` holding the map-frame point ``(x, y)``, or
        ``None`` off the grid. Raises ``ValueError`` without a frame.
        """

class Plan:
    """A coverage plan: the walk, its metrics, the validator's verdict and, on a map with a
    frame, its map-frame waypoints.

    Made by :func:`boustro.plan`. Arrays are new on every access. ``to_json()`` is the
    command line's ``--json`` document, byte for byte. Plans can be pickled.
    """

    @property
    def path(self) -> npt.NDArray[np.int32]:
        """The walk: an ``(N, 2)`` int32 array of ``[row, col]``, each consecutive pair one
        legal step.
        """
    @property
    def length(self) -> float:
        """The walked length in cell units (a straight step 1, a diagonal ``sqrt(2)``)."""
    @property
    def metrics(self) -> Dict[str, Any]:
        """The metrics, as the JSON's ``metrics`` object: the paper's (Eq. 9-12) and the
        honest ones (coverage, revisits, turns, lower bound, ...).
        """
    @property
    def valid(self) -> bool:
        """Whether the independent validator accepts the walk."""
    @property
    def validation(self) -> str:
        """The validator's one-line verdict."""
    @property
    def waypoints(self) -> Optional[npt.NDArray[np.float64]]:
        """Map-frame waypoints, an ``(M, 3)`` float64 array of ``x, y`` in metres and
        ``yaw`` in radians (every cell, or only turning points with
        ``waypoints="turns"``); ``None`` when the grid has no map frame.
        """
    @property
    def waypoint_kinds(self) -> Optional[List[str]]:
        """``"cover"`` or ``"transit"`` for each waypoint (``None`` without a map frame)."""
    @property
    def cover(self) -> npt.NDArray[np.bool_]:
        """For each cell of ``path``: ``True`` where the walk first enters a cell to cover
        (a cover waypoint), ``False`` for transit.
        """
    @property
    def cover_length(self) -> float:
        """Length of the cover steps (those that enter a cell to cover for the first time)."""
    @property
    def transit_length(self) -> float:
        """Length of the transit steps."""
    @property
    def start(self) -> Tuple[int, int]:
        """Where the walk starts, ``(row, col)``."""
    @property
    def end(self) -> Tuple[int, int]:
        """Where the walk ends, ``(row, col)``."""
    @property
    def planner(self) -> str:
        """The planner's name."""
    @property
    def connectivity(self) -> int:
        """8 or 4."""
    @property
    def options(self) -> Dict[str, Any]:
        """The options the plan was made with, as the JSON's ``options``."""
    @property
    def time_limit_reached(self) -> bool:
        """Whether ``max_seconds`` cut the search short (the walk then depends on the
        machine's speed); ``False`` without a limit.
        """
    @property
    def shape(self) -> Tuple[int, int]:
        """``(rows, cols)`` of the grid planned on."""
    @property
    def resolution(self) -> Optional[float]:
        """Metres per planned cell (``None`` without a map frame)."""
    @property
    def origin(self) -> Optional[Tuple[float, float, float]]:
        """``(x, y, yaw)`` of the planned grid's lower-left corner (``None`` without a frame)."""
    @property
    def map_file(self) -> Optional[str]:
        """The map file, absolute, as the JSON's ``map_file`` (``None`` for a numpy grid)."""
    @property
    def unreachable(self) -> npt.NDArray[np.int32]:
        """Cells to cover that the start cannot reach, ``(K, 2)`` int32 (not part of the
        coverage claim).
        """
    @property
    def region(self) -> Optional[npt.NDArray[np.bool_]]:
        """The region the plan covered, ``(rows, cols)`` bool, or ``None``."""
    @property
    def keepout(self) -> Optional[npt.NDArray[np.bool_]]:
        """The keep-out cells, ``(rows, cols)`` bool, or ``None``."""
    def to_json(self) -> str:
        """The plan as the command line's ``--json`` document (schema: docs/json-schema.md),
        the same text byte for byte for the same map and options.
        """

class Route:
    """A shortest path between two cells (A*), as the command line's ``route`` finds it."""

    @property
    def path(self) -> npt.NDArray[np.int32]:
        """The cells from ``a`` to ``b`` inclusive, ``(N, 2)`` int32."""
    @property
    def length(self) -> float:
        """The exact length (a straight step 1, a diagonal ``sqrt(2)``)."""
    def to_json(self) -> str:
        """The command line's ``route --json`` document: ``{connectivity, from, length,
        path, to}``.
        """

class Validation:
    """What the independent validator found (``bool(v)`` is ``v.valid``)."""

    @property
    def valid(self) -> bool:
        """True when the walk starts at the start, every step is legal (no jump, no obstacle,
        no corner cut, no keep-out cell), it ends at the end asked for, it covers every
        reachable cell to cover, and its length is the one reported.
        """
    @property
    def summary(self) -> str:
        """One line: ``valid: N of M reachable cells covered`` or ``invalid: ...``."""
    @property
    def reachable(self) -> int:
        """Cells to cover reachable from the start."""
    @property
    def covered(self) -> int:
        """Of them, the cells the walk visits."""
    @property
    def missed_count(self) -> int:
        """How many reachable cells to cover the walk misses."""
    @property
    def missed(self) -> npt.NDArray[np.int32]:
        """The first (at most 100) of them, ``(K, 2)`` int32."""
    @property
    def jumps(self) -> int:
        """Steps to a cell that is not a neighbour (or standing still)."""
    @property
    def obstacle_entries(self) -> int:
        """Steps onto an obstacle or off the map."""
    @property
    def corner_cuts(self) -> int:
        """Diagonal steps past a blocked corner."""
    @property
    def forbidden_entries(self) -> int:
        """Steps onto a keep-out cell (or, with ``stay_inside``, a cell outside the region)."""
    @property
    def wrong_start(self) -> bool:
        """The walk does not begin at the start."""
    @property
    def start_blocked(self) -> bool:
        """The start is not a free cell of the map."""
    @property
    def wrong_end(self) -> bool:
        """The walk does not end at the end asked for."""
    @property
    def walked_length(self) -> float:
        """The length walked, by the straight-line length of every step."""
    @property
    def reported_length(self) -> float:
        """The length the walk was reported with (``length=``, the plan's, or the walked
        length).
        """
    def __bool__(self) -> bool: ...

def load_map(
    path: Union[str, os.PathLike],
    tool_size: Optional[float] = None,
    *,
    tool_cells: Optional[int] = None,
    inflate: Optional[float] = None,
    unknown: str = "obstacle",
    resolution: Optional[float] = None,
    free_threshold: Optional[int] = None,
    partial_cells: Optional[str] = None,
    format: Optional[str] = None,
    max_cells: int = 100000000,
) -> Map:
    """Read a map file of any format the command line reads, with its frame, and reduce it
    to the tool's size as ``boustro plan`` does.

    Parameters
    ----------
    path : str or os.PathLike
        A ROS map_server YAML (with the PGM/PNG it names), a PNG/PGM image, a Moving AI
        ``.map`` or ASCII rows of ``.`` and ``#``; chosen by extension, else by contents.
    tool_size : float, optional
        Plan for a square tool this wide (metres): each planned cell is ``k x k`` map cells
        with ``k = floor(tool_size / resolution)`` (``--tool-size``).
    tool_cells : int, optional
        Plan for a tool this many map cells wide, no resolution needed (``--tool-cells``).
    inflate : float, optional
        Keep this clearance (metres) from obstacles: map cells within it are blocked
        before the reduction (``--inflate``).
    unknown : str
        What unknown cells of a ROS map (transparent pixels of an image) become:
        ``"obstacle"`` (the default) or ``"free"`` (``--unknown``).
    resolution : float, optional
        Metres per cell for maps without one (images, ``.map``, ASCII); gives them a map
        frame with origin (0, 0) (``--resolution``).
    free_threshold : int, optional
        Plain images: a pixel is free if its grey value is at least this, default 250
        (``--free-threshold``).
    partial_cells : str, optional
        When a planned cell with blocked map cells is free: ``"all"`` (the default: only
        if every map cell is free), ``"majority"`` or ``"any"`` (``--partial-cells``).
    format : str, optional
        Read as ``"ros"``, ``"image"``, ``"movingai"`` or ``"ascii"`` whatever the
        extension (``--format``).
    max_cells : int
        The largest map accepted, in cells, checked before decoding (``--max-cells``).

    Returns
    -------
    Map

    Raises
    ------
    OSError
        The file (or the image a YAML names) cannot be read: ``FileNotFoundError``,
        ``IsADirectoryError``, ``PermissionError``, with the CLI's message.
    ValueError
        Bad contents or options, with the message the CLI prints, which names the CLI's
        options (``--tool-size``, ``--max-cells``): the keyword arguments of the same name.

    The GIL is released while reading.
    """

def plan(
    grid: GridLike,
    start: Optional[Cell] = None,
    planner: str = "best",
    *,
    connectivity: int = 8,
    return_home: bool = False,
    heuristic: str = "euclidean",
    effort: str = "normal",
    turn_weight: float = 0.0,
    max_seconds: Optional[float] = None,
    end: Optional[Cell] = None,
    region: Optional[ZoneLike] = None,
    keepout: Optional[Union[ZoneLike, Sequence[ZoneLike]]] = None,
    stay_inside: bool = False,
    start_pose: Optional[Tuple[float, float]] = None,
    end_pose: Optional[Tuple[float, float]] = None,
    waypoints: str = "all",
) -> Plan:
    """Plan a coverage walk of every free cell reachable from the start, as ``boustro plan``.

    Parameters
    ----------
    grid : Map or numpy.ndarray
        A :class:`Map` (from :func:`load_map` or :meth:`Map.from_array`) or a 2-D ``bool``
        or ``uint8`` array in C or Fortran order: ``True`` (nonzero) is a free cell, row 0
        is the top of the map.
    start : (row, col) or "ROW,COL", optional
        The start cell of the planned grid. Default: the free cell nearest the lower-left
        corner (the paper's rule); on ROS and image maps within the largest free area;
        with zones, a cell they allow.
    planner : str
        ``"best"`` (the default), ``"paper"`` (the paper's method), ``"boustrophedon"``,
        ``"zigzag"``, ``"tsp"`` or ``"astar-assisted"`` (see :func:`planners`).
    connectivity : int
        8 (diagonal steps, never cutting a blocked corner) or 4.
    return_home : bool
        Walk back to the start at the end.
    heuristic : str
        A* heuristic for transitions: ``"euclidean"``, ``"octile"`` or ``"manhattan"``.
    effort : str
        For ``best``: ``"fast"``, ``"normal"`` or ``"thorough"``, counted in work done,
        never in time, so a plan is the same on every machine.
    turn_weight : float
        For ``best``: the cost of one turn in cell lengths (``length + W x turns``), at
        least 0; 0 keeps the shortest walk.
    max_seconds : float, optional
        For ``best``: stop the search after this many seconds and keep the shortest walk
        found by then (at least 0). Opt-in: a search cut short depends on the machine's
        speed, so the same input may give another walk; ``Plan.time_limit_reached`` says
        whether it was. Default: no limit.
    end : (row, col) or "ROW,COL", optional
        A cell the walk must end in (a dock).
    region : numpy.ndarray or path, optional
        Cover only these cells: a bool / uint8 array of the planned grid's shape, or a zone
        file as the CLI's ``--region`` (GeoJSON in map-frame metres, a ROS YAML mask, an
        image of the map's size), placed on the map's fine grid and then on the planned one.
    keepout : numpy.ndarray, path or list of them, optional
        Never enter these cells, not even in transit (the CLI's ``--keepout``; a list is
        the union).
    stay_inside : bool
        With ``region``: transit stays inside it too.
    start_pose : (x, y), optional
        Start at this map-frame position in metres (maps with a frame), as ``--start-pose``.
    end_pose : (x, y), optional
        End at this map-frame position (a dock), as ``--end-pose``.
    waypoints : str
        ``"all"`` (every cell) or ``"turns"`` (the start, the end and the cells where the
        heading changes), for ``Plan.waypoints`` and the JSON's ``waypoints``.

    Returns
    -------
    Plan
        ``Plan.to_json()`` is the CLI's ``--json`` for the same map and options.

    Raises
    ------
    ValueError
        A bad value, with the message the CLI prints; for a map read from a file it starts
        with the map's path as given (``maps/h1.map: start 9,9 is outside the 5 x 5 map
        (expected a row below 5 and a column below 5)``), for a numpy grid it has no prefix.
    OSError
        A zone file that cannot be read (``FileNotFoundError``, ...).
    TypeError
        An argument of the wrong type, such as a grid of another dtype.

    The GIL is released while planning, so threads plan maps in parallel.
    """

def route(
    grid: GridLike,
    a: Cell,
    b: Cell,
    *,
    connectivity: int = 8,
    heuristic: str = "euclidean",
) -> Route:
    """The shortest path from ``a`` to ``b`` (A*), as ``boustro route``.

    Parameters
    ----------
    grid : Map or numpy.ndarray
        As for :func:`plan` (a map's planned grid).
    a, b : (row, col) or "ROW,COL"
        From and to: free cells of the grid.
    connectivity : int
        8 (diagonals without corner cutting) or 4.
    heuristic : str
        ``"euclidean"``, ``"octile"`` or ``"manhattan"`` (not admissible with 8).

    Returns
    -------
    Route
        ``path`` (``(N, 2)`` int32, ``a`` to ``b``) and ``length``.

    Raises
    ------
    ValueError
        An end outside the map or on an obstacle, or no path between them, with the CLI's
        message (which names the ends ``--from`` and ``--to``).
    """

def validate(
    grid: GridLike,
    path: Union[Plan, npt.ArrayLike],
    *,
    start: Optional[Cell] = None,
    connectivity: Optional[int] = None,
    region: Optional[ZoneLike] = None,
    keepout: Optional[Union[ZoneLike, Sequence[ZoneLike]]] = None,
    stay_inside: bool = False,
    end: Optional[Cell] = None,
    length: Optional[float] = None,
) -> Validation:
    """Check a walk with the independent validator (it shares no code with the planners).

    Parameters
    ----------
    grid : Map or numpy.ndarray
        The grid the walk claims to cover (a map's planned grid).
    path : Plan or array-like
        A :class:`Plan` (checked under its own zones, start and end), or an ``(N, 2)``
        array-like of whole numbers ``[row, col]``.
    start : (row, col), optional
        Where the walk must begin; default its first cell.
    connectivity : int, optional
        8 (the default) or 4: which steps are legal.
    region, keepout, stay_inside :
        The zones the walk must respect, as for :func:`plan`.
    end : (row, col), optional
        Where the walk must end.
    length : float, optional
        The length the walk is claimed to have; default the walked length (a plan's own).

    Returns
    -------
    Validation
        ``valid``, a one-line ``summary`` and what was found; ``bool(v)`` is ``v.valid``.
    """

def planners() -> Dict[str, str]:
    """The planners, ``{name: description}``, in the order ``boustro planners`` lists them."""

def default_start(grid: GridLike) -> Optional[Tuple[int, int]]:
    """The paper's start rule: the free cell nearest the lower-left corner, ``(row, col)``,
    or ``None`` when the grid has no free cell.
    """

def start_in_largest_area(grid: GridLike) -> Optional[Tuple[int, int]]:
    """The paper's start rule within the largest connected free area (the default start on
    ROS and image maps), ``(row, col)``, or ``None`` when the grid has no free cell.
    """
