/* perception.geometric._percept_glue: the geometric mode's frame, from SensorFrame to Percepts.
 *
 * Why C, and what Python hands over: see perception/geometric/glue.py. This file knows no
 * layout: the records the kernel reads and writes, the attributes a frame's numbers are read
 * from and the percept classes all come from glue.prepare, once a camera.
 *
 * prepare(entry, arrays, layout, classes, names) checks what it is given and returns a
 * camera (a capsule):
 *   entry    the kernel's C entry point: void (void **arrays, int64 *counts, int64 *written)
 *   arrays   ((array, count), ...): each kernel argument and the count the kernel gets with it
 *   layout   (roles, frame reader, robots path, robot reader, team path, time path,
 *            object places, crossing places): roles {"frame", "robots", "objects",
 *            "crossings", "points"} -> index in arrays; a reader (record length, ((place,
 *            path), ...)) fills records of float64 numbers, a path of attribute names and
 *            item numbers reading each from the frame (or robot); places (record length,
 *            {field: place}) say where the kernel's output records keep each field
 *   classes  (BallPercept, LandmarkPercept, RobotPercept, LineCrossing, LinePoints,
 *            Percepts): slotted classes, their slots found here by name
 *   names    (landmarks, first robot row, crossing kinds): the (name, kind) of each object
 *            row before the first robot (row 0, the ball: None), the kind of each crossing
 * perceive(frame, camera) returns the frame's Percepts; None when the kernel refuses the
 * camera; or, when the robot records have no room for the frame's robots, their number.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <structmember.h>

typedef void (*kernel_fn)(void **, long long *, long long *);

/* One field of a record the frame is read into: its place (in float64 numbers) and the path
 * (a tuple of attribute names and item numbers) it is read from, with its name for errors */
typedef struct {
    Py_ssize_t place;
    PyObject *path;  /* held */
    PyObject *label; /* "pose.x", held */
} Source;

typedef struct {
    Py_ssize_t length; /* of a record, in float64 numbers */
    Py_ssize_t n;
    Source *sources;
} Reader;

/* A percept class and where the slots it is made with lie in an instance */
#define MAX_SLOTS 8
typedef struct {
    PyTypeObject *type; /* held */
    Py_ssize_t n;
    Py_ssize_t offsets[MAX_SLOTS];
} Class;

/* The slots each percept class is made with, in the order this file gives their values */
enum { BALL, LANDMARK, ROBOT, CROSSING, LINE_POINTS, PERCEPTS, N_CLASSES };
static const char *const SLOTS[N_CLASSES][MAX_SLOTS] = {
    {"distance", "bearing", "distance_from_size", "distance_from_geometry"},
    {"name", "kind", "distance", "bearing", "distance_reliable"},
    {"team", "distance", "bearing"},
    {"x", "y", "kind"},
    {"xs", "ys"},
    {"time", "ball", "landmarks", "line_points", "crossings", "robots", "acoustic"},
};

enum { FRAME_ARRAY, ROBOTS_ARRAY, OBJECTS_ARRAY, CROSSINGS_ARRAY, POINTS_ARRAY, N_ROLES };
static const char *const ROLES[N_ROLES] = {"frame", "robots", "objects", "crossings", "points"};

/* What prepare() checked once */
typedef struct {
    kernel_fn kernel;
    Py_ssize_t n_arrays;
    PyObject **held;       /* the arrays */
    void **data;           /* their data */
    long long *counts;     /* the kernel's counts (the robots' is set each frame) */
    Py_ssize_t *bytes;     /* each array's size */
    Py_ssize_t role[N_ROLES];
    Reader frame, robot;
    PyObject *robots_path, *team_path, *time_path;    /* held */
    PyObject *robots_label, *team_label, *time_label; /* "robots" ..., held */
    Py_ssize_t object_length, object_row, object_distance, object_bearing, object_cut,
        object_foot;
    Py_ssize_t crossing_length, crossing_x, crossing_y, crossing_kind;
    PyObject *landmarks, *crossing_kinds; /* tuples, held */
    Py_ssize_t first_robot;
    Class classes[N_CLASSES];
} Camera;

static const char *CAMERA = "perception.geometric._percept_glue.Camera";

static void release_reader(Reader *r) {
    for (Py_ssize_t i = 0; i < r->n; i++) {
        Py_XDECREF(r->sources[i].path);
        Py_XDECREF(r->sources[i].label);
    }
    PyMem_Free(r->sources);
}

static void release_camera(PyObject *capsule) {
    Camera *c = PyCapsule_GetPointer(capsule, CAMERA);
    if (c == NULL)
        return;
    for (Py_ssize_t i = 0; i < c->n_arrays; i++)
        Py_XDECREF(c->held[i]);
    PyMem_Free(c->held);
    PyMem_Free(c->data);
    PyMem_Free(c->counts);
    PyMem_Free(c->bytes);
    release_reader(&c->frame);
    release_reader(&c->robot);
    Py_XDECREF(c->robots_path);
    Py_XDECREF(c->team_path);
    Py_XDECREF(c->time_path);
    Py_XDECREF(c->robots_label);
    Py_XDECREF(c->team_label);
    Py_XDECREF(c->time_label);
    Py_XDECREF(c->landmarks);
    Py_XDECREF(c->crossing_kinds);
    for (int i = 0; i < N_CLASSES; i++)
        Py_XDECREF(c->classes[i].type);
    PyMem_Free(c);
}

/* -- reading a frame ------------------------------------------------------------------------ */

/* "frame." or "frame.robots[j].": where the field a label names lies (robot -1: the frame) */
static PyObject *where(Py_ssize_t robot) {
    return robot < 0 ? PyUnicode_FromString("frame.")
                     : PyUnicode_FromFormat("frame.robots[%zd].", robot);
}

/* One step of a path from `obj` on (an attribute name or an item number), a new reference;
 * on failure a TypeError naming the field at fault: `label` of the frame or of its robot */
static PyObject *step_from(PyObject *obj, PyObject *step, Py_ssize_t robot, PyObject *label) {
    PyObject *next = PyLong_Check(step) ? PyObject_GetItem(obj, step) : PyObject_GetAttr(obj, step);
    if (next == NULL) {
        PyObject *type, *value, *trace, *at;
        PyErr_Fetch(&type, &value, &trace);
        if ((at = where(robot)) != NULL) {
            PyErr_Format(PyExc_TypeError, "%U%U: cannot read it from %R (%S)", at, label, obj,
                         value ? value : Py_None);
            Py_DECREF(at);
        }
        Py_XDECREF(type);
        Py_XDECREF(value);
        Py_XDECREF(trace);
    }
    return next;
}

/* The value `path` names from `obj` on, its steps from `first` on, a new reference */
static PyObject *follow_from(PyObject *obj, PyObject *path, Py_ssize_t first, Py_ssize_t robot,
                             PyObject *label) {
    Py_INCREF(obj);
    for (Py_ssize_t i = first; obj != NULL && i < PyTuple_GET_SIZE(path); i++) {
        PyObject *next = step_from(obj, PyTuple_GET_ITEM(path, i), robot, label);
        Py_DECREF(obj);
        obj = next;
    }
    return obj;
}

static PyObject *follow(PyObject *obj, PyObject *path, Py_ssize_t robot, PyObject *label) {
    return follow_from(obj, path, 0, robot, label);
}

/* One record of `reader` at `record`, read from `obj`; -1 with a TypeError naming the field */
static int read_record(const Reader *reader, PyObject *obj, double *record, Py_ssize_t robot) {
    /* paths in a row that start alike (pose.x, pose.y) share their first step's object */
    PyObject *shared = NULL, *shared_step = NULL;
    int status = -1;
    for (Py_ssize_t i = 0; i < reader->n; i++) {
        const Source *s = &reader->sources[i];
        PyObject *value, *step = PyTuple_GET_ITEM(s->path, 0);
        if (PyTuple_GET_SIZE(s->path) == 1) {
            value = follow(obj, s->path, robot, s->label);
        } else {
            if (step != shared_step) {
                Py_XDECREF(shared);
                shared_step = step;
                shared = step_from(obj, step, robot, s->label);
                if (shared == NULL)
                    goto done;
            }
            value = follow_from(shared, s->path, 1, robot, s->label);
        }
        if (value == NULL)
            goto done;
        double d = PyFloat_AsDouble(value);
        if (d == -1.0 && PyErr_Occurred()) {
            PyErr_Clear();
            PyObject *at = where(robot);
            if (at != NULL) {
                PyErr_Format(PyExc_TypeError, "%U%U: %R is no number", at, s->label, value);
                Py_DECREF(at);
            }
            Py_DECREF(value);
            goto done;
        }
        Py_DECREF(value);
        record[s->place] = d;
    }
    status = 0;
done:
    Py_XDECREF(shared);
    return status;
}

/* The frame's and its robots' records into the kernel's arrays: the robots' count; -2 and
 * *needed when their array has no room; -1 with an exception set */
static Py_ssize_t read_frame(Camera *c, PyObject *frame, Py_ssize_t *needed) {
    if (read_record(&c->frame, frame, c->data[c->role[FRAME_ARRAY]], -1) < 0)
        return -1;
    PyObject *robots = follow(frame, c->robots_path, -1, c->robots_label);
    if (robots == NULL)
        return -1;
    PyObject *seq = PySequence_Fast(robots, "");
    if (seq == NULL)
        PyErr_Format(PyExc_TypeError, "frame.%U: %R is not a sequence", c->robots_label, robots);
    Py_DECREF(robots);
    if (seq == NULL)
        return -1;
    Py_ssize_t n = PySequence_Fast_GET_SIZE(seq), at = c->role[ROBOTS_ARRAY];
    if ((n * c->robot.length) * 8 > c->bytes[at]) {
        Py_DECREF(seq);
        *needed = n;
        return -2;
    }
    double *records = c->data[at];
    PyObject **items = PySequence_Fast_ITEMS(seq);
    for (Py_ssize_t j = 0; j < n; j++) {
        if (read_record(&c->robot, items[j], records + j * c->robot.length, j) < 0) {
            Py_DECREF(seq);
            return -1;
        }
    }
    Py_DECREF(seq);
    return n;
}

/* -- making the percepts -------------------------------------------------------------------- */

/* An instance of a slotted class with its slots set to `values`, without its __init__ */
static PyObject *make(const Class *cls, PyObject *const *values) {
    PyObject *obj = cls->type->tp_alloc(cls->type, 0); /* slots start out NULL */
    if (obj == NULL)
        return NULL;
    for (Py_ssize_t i = 0; i < cls->n; i++)
        *(PyObject **)((char *)obj + cls->offsets[i]) = Py_NewRef(values[i]);
    return obj;
}

static int append_new(PyObject *list, const Class *cls, PyObject *const *values) {
    PyObject *obj = make(cls, values);
    if (obj == NULL)
        return -1;
    int status = PyList_Append(list, obj);
    Py_DECREF(obj);
    return status;
}

/* The team of robot j of the frame, a new reference */
static PyObject *team_of(const Camera *c, PyObject *frame, Py_ssize_t j) {
    PyObject *robots = follow(frame, c->robots_path, -1, c->robots_label);
    if (robots == NULL)
        return NULL;
    PyObject *robot = PySequence_GetItem(robots, j);
    Py_DECREF(robots);
    if (robot == NULL)
        return NULL;
    PyObject *team = follow(robot, c->team_path, j, c->team_label);
    Py_DECREF(robot);
    return team;
}

/* One OBJECT record as its percept */
static int add_object(const Camera *c, PyObject *frame, const double *o, PyObject **ball,
                      PyObject *landmarks, PyObject *robots) {
    double row_value = o[c->object_row];
    if (!(row_value >= 0 && row_value < (double)PY_SSIZE_T_MAX)) {
        PyErr_SetString(PyExc_ValueError, "object row out of range");
        return -1;
    }
    Py_ssize_t row = (Py_ssize_t)row_value;
    PyObject *distance = PyFloat_FromDouble(o[c->object_distance]);
    PyObject *bearing = PyFloat_FromDouble(o[c->object_bearing]);
    int status = -1;
    if (distance == NULL || bearing == NULL)
        goto done;
    if (row == 0) { /* BallPercept(d, b, None if cut else d, d) */
        PyObject *size = o[c->object_cut] != 0.0 ? Py_None : distance;
        PyObject *values[4] = {distance, bearing, size, distance};
        PyObject *made = make(&c->classes[BALL], values);
        if (made != NULL) {
            Py_DECREF(*ball);
            *ball = made;
            status = 0;
        }
    } else if (row < c->first_robot) { /* LandmarkPercept(name, kind, d, b, foot in image) */
        PyObject *mark = PyTuple_GET_ITEM(c->landmarks, row); /* checked by prepare() */
        PyObject *reliable = o[c->object_foot] > 0 ? Py_True : Py_False;
        PyObject *values[5] = {PyTuple_GET_ITEM(mark, 0), PyTuple_GET_ITEM(mark, 1), distance,
                               bearing, reliable};
        status = append_new(landmarks, &c->classes[LANDMARK], values);
    } else { /* RobotPercept(team, d, b) */
        PyObject *team = team_of(c, frame, row - c->first_robot);
        if (team != NULL) {
            PyObject *values[3] = {team, distance, bearing};
            status = append_new(robots, &c->classes[ROBOT], values);
            Py_DECREF(team);
        }
    }
done:
    Py_XDECREF(distance);
    Py_XDECREF(bearing);
    return status;
}

/* One CROSSING record as a LineCrossing */
static int add_crossing(const Camera *c, const double *r, PyObject *crossings) {
    double kind_value = r[c->crossing_kind];
    if (!(kind_value >= 0 && kind_value < (double)PyTuple_GET_SIZE(c->crossing_kinds))) {
        PyErr_SetString(PyExc_ValueError, "crossing kind row out of range");
        return -1;
    }
    PyObject *x = PyFloat_FromDouble(r[c->crossing_x]), *y = PyFloat_FromDouble(r[c->crossing_y]);
    int status = -1;
    if (x != NULL && y != NULL) {
        PyObject *values[3] = {x, y, PyTuple_GET_ITEM(c->crossing_kinds, (Py_ssize_t)kind_value)};
        status = append_new(crossings, &c->classes[CROSSING], values);
    }
    Py_XDECREF(x);
    Py_XDECREF(y);
    return status;
}

static PyObject *float_list(const double *values, Py_ssize_t n) {
    PyObject *list = PyList_New(n);
    if (list == NULL)
        return NULL;
    for (Py_ssize_t i = 0; i < n; i++) {
        PyObject *f = PyFloat_FromDouble(values[i]);
        if (f == NULL) {
            Py_DECREF(list);
            return NULL;
        }
        PyList_SET_ITEM(list, i, f);
    }
    return list;
}

/* What the kernel wrote, as a Percepts */
static PyObject *build(const Camera *c, PyObject *frame, const long long *written) {
    PyObject *ball = Py_NewRef(Py_None), *landmarks = PyList_New(0), *robots = PyList_New(0),
             *crossings = PyList_New(0), *acoustic = PyList_New(0), *points = NULL, *xs = NULL,
             *ys = NULL, *time = NULL, *result = NULL;
    if (landmarks == NULL || robots == NULL || crossings == NULL || acoustic == NULL)
        goto done;
    const double *objects = c->data[c->role[OBJECTS_ARRAY]];
    for (long long i = 0; i < written[0]; i++)
        if (add_object(c, frame, objects + i * c->object_length, &ball, landmarks, robots) < 0)
            goto done;
    const double *found = c->data[c->role[CROSSINGS_ARRAY]];
    for (long long i = 0; i < written[1]; i++)
        if (add_crossing(c, found + i * c->crossing_length, crossings) < 0)
            goto done;
    Py_ssize_t n_points = (Py_ssize_t)written[2], at = c->role[POINTS_ARRAY];
    if (n_points) { /* LinePoints(xs, ys) of the point rows x, y */
        const double *rows = c->data[at];
        xs = float_list(rows, n_points);
        ys = xs == NULL ? NULL : float_list(rows + c->counts[at], n_points);
        if (ys == NULL)
            goto done;
        PyObject *values[2] = {xs, ys};
        points = make(&c->classes[LINE_POINTS], values);
    } else {
        points = PyList_New(0);
    }
    if (points == NULL || (time = follow(frame, c->time_path, -1, c->time_label)) == NULL)
        goto done;
    PyObject *values[7] = {time, ball, landmarks, points, crossings, robots, acoustic};
    result = make(&c->classes[PERCEPTS], values);
done:
    Py_XDECREF(ball);
    Py_XDECREF(landmarks);
    Py_XDECREF(robots);
    Py_XDECREF(crossings);
    Py_XDECREF(acoustic);
    Py_XDECREF(points);
    Py_XDECREF(xs);
    Py_XDECREF(ys);
    Py_XDECREF(time);
    return result;
}

static PyObject *perceive(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    (void)self;
    if (nargs != 2) {
        PyErr_SetString(PyExc_TypeError, "perceive(frame, camera)");
        return NULL;
    }
    PyObject *frame = args[0];
    Camera *c = PyCapsule_GetPointer(args[1], CAMERA);
    if (c == NULL)
        return NULL;
    Py_ssize_t needed = 0, n_robots = read_frame(c, frame, &needed);
    if (n_robots == -1)
        return NULL;
    if (n_robots == -2) /* room for more robots first */
        return PyLong_FromSsize_t(needed);
    c->counts[c->role[ROBOTS_ARRAY]] = n_robots;
    long long written[3] = {0, 0, 0};
    c->kernel(c->data, c->counts, written);
    if (written[0] == -1)
        Py_RETURN_NONE;
    Py_ssize_t objects = c->role[OBJECTS_ARRAY], found = c->role[CROSSINGS_ARRAY];
    Py_ssize_t points = c->role[POINTS_ARRAY];
    if (written[0] < 0 || written[1] < 0 || written[2] < 0 ||
        written[0] * c->object_length * 8 > c->bytes[objects] ||
        written[1] * c->crossing_length * 8 > c->bytes[found] || written[2] > c->counts[points]) {
        PyErr_SetString(PyExc_RuntimeError, "the kernel's counts run past its output");
        return NULL;
    }
    return build(c, frame, written);
}

/* -- prepare -------------------------------------------------------------------------------- */

static int fail(PyObject *error, const char *message) {
    PyErr_SetString(error, message);
    return -1;
}

/* `obj` as a path: a tuple of strings and integers, held */
static int hold_path(PyObject *obj, PyObject **dst, const char *what) {
    if (!PyTuple_Check(obj) || PyTuple_GET_SIZE(obj) == 0) {
        PyErr_Format(PyExc_TypeError, "layout: %s is no path (a tuple of names and items)", what);
        return -1;
    }
    for (Py_ssize_t i = 0; i < PyTuple_GET_SIZE(obj); i++) {
        PyObject *step = PyTuple_GET_ITEM(obj, i);
        if (!PyUnicode_Check(step) && !PyLong_Check(step)) {
            PyErr_Format(PyExc_TypeError, "layout: %s step %R is no name or item", what, step);
            return -1;
        }
    }
    *dst = Py_NewRef(obj);
    return 0;
}

/* "pose.x", "ball[0]" for a path */
static PyObject *label_of(PyObject *path) {
    PyObject *label = PyUnicode_FromString("");
    for (Py_ssize_t i = 0; label != NULL && i < PyTuple_GET_SIZE(path); i++) {
        PyObject *step = PyTuple_GET_ITEM(path, i), *next;
        if (PyLong_Check(step))
            next = PyUnicode_FromFormat("%U[%S]", label, step);
        else
            next = PyUnicode_FromFormat(i ? "%U.%U" : "%U%U", label, step);
        Py_DECREF(label);
        label = next;
    }
    return label;
}

/* A reader (record length, ((place, path), ...)) */
static int hold_reader(PyObject *obj, Reader *r, const char *what) {
    if (!PyTuple_Check(obj) || PyTuple_GET_SIZE(obj) != 2 ||
        !PyTuple_Check(PyTuple_GET_ITEM(obj, 1))) {
        PyErr_Format(PyExc_TypeError, "layout: %s reader as (length, ((place, path), ...))", what);
        return -1;
    }
    r->length = PyLong_AsSsize_t(PyTuple_GET_ITEM(obj, 0));
    if (r->length == -1 && PyErr_Occurred())
        return -1;
    PyObject *sources = PyTuple_GET_ITEM(obj, 1);
    Py_ssize_t n = PyTuple_GET_SIZE(sources);
    if ((r->sources = PyMem_Calloc(n ? n : 1, sizeof(Source))) == NULL) {
        PyErr_NoMemory();
        return -1;
    }
    for (Py_ssize_t i = 0; i < n; i++) {
        PyObject *pair = PyTuple_GET_ITEM(sources, i);
        if (!PyTuple_Check(pair) || PyTuple_GET_SIZE(pair) != 2) {
            PyErr_Format(PyExc_TypeError, "layout: %s source %zd as (place, path)", what, i);
            return -1;
        }
        Source *s = &r->sources[i];
        s->place = PyLong_AsSsize_t(PyTuple_GET_ITEM(pair, 0));
        if (s->place == -1 && PyErr_Occurred())
            return -1;
        r->n = i + 1; /* (released from here on) */
        if (s->place < 0 || s->place >= r->length) {
            PyErr_Format(PyExc_ValueError, "layout: %s place %zd outside its record", what,
                         s->place);
            return -1;
        }
        if (hold_path(PyTuple_GET_ITEM(pair, 1), &s->path, what) < 0 ||
            (s->label = label_of(s->path)) == NULL)
            return -1;
    }
    return 0;
}

/* The place of field `name` in a places pair (record length, {field: place}) */
static int place_of(PyObject *places, const char *name, Py_ssize_t *dst, Py_ssize_t *length) {
    if (!PyTuple_Check(places) || PyTuple_GET_SIZE(places) != 2 ||
        !PyDict_Check(PyTuple_GET_ITEM(places, 1)))
        return fail(PyExc_TypeError, "layout: places as (length, {field: place})");
    *length = PyLong_AsSsize_t(PyTuple_GET_ITEM(places, 0));
    if (*length == -1 && PyErr_Occurred())
        return -1;
    PyObject *value = PyDict_GetItemString(PyTuple_GET_ITEM(places, 1), name); /* borrowed */
    if (value == NULL) {
        PyErr_Format(PyExc_TypeError, "layout: the kernel's records have no field %s", name);
        return -1;
    }
    *dst = PyLong_AsSsize_t(value);
    if (*dst == -1 && PyErr_Occurred())
        return -1;
    if (*dst < 0 || *dst >= *length) {
        PyErr_Format(PyExc_ValueError, "layout: field %s outside its record", name);
        return -1;
    }
    return 0;
}

/* Class i: the type, and the offset of each slot it is made with (SLOTS[i]); the class may
 * have no other slot, which would stay unset */
static int hold_class(PyObject *type_obj, int i, Class *cls) {
    if (!PyType_Check(type_obj)) {
        PyErr_Format(PyExc_TypeError, "classes: %R is no class", type_obj);
        return -1;
    }
    PyTypeObject *type = (PyTypeObject *)type_obj;
    Py_ssize_t own = 0, pos = 0;
    PyObject *key, *descr;
    while (PyDict_Next(type->tp_dict, &pos, &key, &descr))
        if (PyObject_TypeCheck(descr, &PyMemberDescr_Type) &&
            ((PyMemberDescrObject *)descr)->d_common.d_type == type)
            own++;
    cls->n = 0;
    for (int j = 0; j < MAX_SLOTS && SLOTS[i][j] != NULL; j++) {
        descr = PyDict_GetItemString(type->tp_dict, SLOTS[i][j]); /* borrowed */
        /* a slot of this very class (another's may lie beyond its instances' end) */
        if (descr == NULL || !PyObject_TypeCheck(descr, &PyMemberDescr_Type) ||
            ((PyMemberDescrObject *)descr)->d_common.d_type != type ||
            ((PyMemberDescrObject *)descr)->d_member->type != T_OBJECT_EX) {
            PyErr_Format(PyExc_TypeError, "%s.%s: not a slot", type->tp_name, SLOTS[i][j]);
            return -1;
        }
        cls->offsets[cls->n++] = ((PyMemberDescrObject *)descr)->d_member->offset;
    }
    if (own != cls->n) {
        PyErr_Format(PyExc_TypeError, "%s: %zd slots, but percepts are made with %zd",
                     type->tp_name, own, cls->n);
        return -1;
    }
    cls->type = (PyTypeObject *)Py_NewRef(type);
    return 0;
}

static int hold_arrays(Camera *c, PyObject *arrays) {
    if (!PyTuple_Check(arrays))
        return fail(PyExc_TypeError, "arrays: a tuple of (array, count)");
    Py_ssize_t n = c->n_arrays = PyTuple_GET_SIZE(arrays);
    c->held = PyMem_Calloc(n ? n : 1, sizeof(PyObject *));
    c->data = PyMem_Calloc(n ? n : 1, sizeof(void *));
    c->counts = PyMem_Calloc(n ? n : 1, sizeof(long long));
    c->bytes = PyMem_Calloc(n ? n : 1, sizeof(Py_ssize_t));
    if (c->held == NULL || c->data == NULL || c->counts == NULL || c->bytes == NULL) {
        PyErr_NoMemory();
        return -1;
    }
    for (Py_ssize_t i = 0; i < n; i++) {
        PyObject *pair = PyTuple_GET_ITEM(arrays, i);
        if (!PyTuple_Check(pair) || PyTuple_GET_SIZE(pair) != 2) {
            PyErr_Format(PyExc_TypeError, "arrays: argument %zd as (array, count)", i);
            return -1;
        }
        Py_buffer view;
        PyObject *array = PyTuple_GET_ITEM(pair, 0);
        if (PyObject_GetBuffer(array, &view, PyBUF_C_CONTIGUOUS | PyBUF_WRITABLE) < 0)
            return -1;
        c->data[i] = view.buf;
        c->bytes[i] = view.len;
        PyBuffer_Release(&view);
        c->held[i] = Py_NewRef(array);
        c->counts[i] = PyLong_AsLongLong(PyTuple_GET_ITEM(pair, 1));
        if (c->counts[i] == -1 && PyErr_Occurred())
            return -1;
    }
    return 0;
}

static int hold_layout(Camera *c, PyObject *layout) {
    if (!PyTuple_Check(layout) || PyTuple_GET_SIZE(layout) != 8 ||
        !PyDict_Check(PyTuple_GET_ITEM(layout, 0)))
        return fail(PyExc_TypeError, "layout: (roles, frame reader, robots path, robot reader, "
                                     "team path, time path, object places, crossing places)");
    PyObject *roles = PyTuple_GET_ITEM(layout, 0);
    for (int r = 0; r < N_ROLES; r++) {
        PyObject *at = PyDict_GetItemString(roles, ROLES[r]); /* borrowed */
        c->role[r] = at == NULL ? -1 : PyLong_AsSsize_t(at);
        if (c->role[r] == -1 && PyErr_Occurred())
            return -1;
        if (c->role[r] < 0 || c->role[r] >= c->n_arrays) {
            PyErr_Format(PyExc_ValueError, "layout: no array has the role %s", ROLES[r]);
            return -1;
        }
    }
    Py_ssize_t object_length, crossing_length;
    if (hold_reader(PyTuple_GET_ITEM(layout, 1), &c->frame, "frame") < 0 ||
        hold_path(PyTuple_GET_ITEM(layout, 2), &c->robots_path, "the robots") < 0 ||
        hold_reader(PyTuple_GET_ITEM(layout, 3), &c->robot, "robot") < 0 ||
        hold_path(PyTuple_GET_ITEM(layout, 4), &c->team_path, "a robot's team") < 0 ||
        hold_path(PyTuple_GET_ITEM(layout, 5), &c->time_path, "the time") < 0 ||
        (c->robots_label = label_of(c->robots_path)) == NULL ||
        (c->team_label = label_of(c->team_path)) == NULL ||
        (c->time_label = label_of(c->time_path)) == NULL)
        return -1;
    PyObject *objects = PyTuple_GET_ITEM(layout, 6), *crossings = PyTuple_GET_ITEM(layout, 7);
    if (place_of(objects, "row", &c->object_row, &object_length) < 0 ||
        place_of(objects, "distance", &c->object_distance, &object_length) < 0 ||
        place_of(objects, "bearing", &c->object_bearing, &object_length) < 0 ||
        place_of(objects, "cut", &c->object_cut, &object_length) < 0 ||
        place_of(objects, "foot_in_image", &c->object_foot, &object_length) < 0 ||
        place_of(crossings, "x", &c->crossing_x, &crossing_length) < 0 ||
        place_of(crossings, "y", &c->crossing_y, &crossing_length) < 0 ||
        place_of(crossings, "kind", &c->crossing_kind, &crossing_length) < 0)
        return -1;
    c->object_length = object_length;
    c->crossing_length = crossing_length;
    if (c->bytes[c->role[FRAME_ARRAY]] < c->frame.length * 8)
        return fail(PyExc_ValueError, "arrays: the frame's has no room for its record");
    Py_ssize_t points = c->role[POINTS_ARRAY];
    if (c->counts[points] < 0 || c->bytes[points] < 2 * 8 * c->counts[points])
        return fail(PyExc_ValueError, "arrays: the points' has no room for two rows");
    return 0;
}

static int hold_names(Camera *c, PyObject *names) {
    if (!PyTuple_Check(names) || PyTuple_GET_SIZE(names) != 3)
        return fail(PyExc_TypeError, "names: (landmarks, first robot row, crossing kinds)");
    c->first_robot = PyLong_AsSsize_t(PyTuple_GET_ITEM(names, 1));
    if (c->first_robot == -1 && PyErr_Occurred())
        return -1;
    PyObject *kinds = PyTuple_GET_ITEM(names, 2);
    /* a tuple of its own: the caller's list may change later */
    if ((c->landmarks = PySequence_Tuple(PyTuple_GET_ITEM(names, 0))) == NULL)
        return -1;
    if (c->first_robot < 1 || PyTuple_GET_SIZE(c->landmarks) != c->first_robot ||
        !PyTuple_Check(kinds))
        return fail(PyExc_TypeError, "names: first_robot landmarks and a tuple of kinds");
    for (Py_ssize_t row = 1; row < c->first_robot; row++) {
        PyObject *mark = PyTuple_GET_ITEM(c->landmarks, row);
        if (!PyTuple_Check(mark) || PyTuple_GET_SIZE(mark) != 2) {
            PyErr_Format(PyExc_TypeError, "names: landmark row %zd has no (name, kind)", row);
            return -1;
        }
    }
    c->crossing_kinds = Py_NewRef(kinds);
    return 0;
}

static PyObject *prepare(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    (void)self;
    if (nargs != 5) {
        PyErr_SetString(PyExc_TypeError, "prepare(entry, arrays, layout, classes, names)");
        return NULL;
    }
    Camera *c = PyMem_Calloc(1, sizeof(Camera));
    if (c == NULL)
        return PyErr_NoMemory();
    PyObject *capsule = PyCapsule_New(c, CAMERA, release_camera);
    if (capsule == NULL) {
        PyMem_Free(c);
        return NULL;
    }
    c->kernel = (kernel_fn)PyLong_AsVoidPtr(args[0]);
    if (c->kernel == NULL) {
        if (!PyErr_Occurred())
            PyErr_SetString(PyExc_ValueError, "entry: the kernel's entry point, not 0");
        goto error;
    }
    PyObject *classes = args[3];
    if (hold_arrays(c, args[1]) < 0 || hold_layout(c, args[2]) < 0 || hold_names(c, args[4]) < 0)
        goto error;
    if (!PyTuple_Check(classes) || PyTuple_GET_SIZE(classes) != N_CLASSES) {
        PyErr_SetString(PyExc_TypeError, "classes: the six percept classes");
        goto error;
    }
    for (int i = 0; i < N_CLASSES; i++)
        if (hold_class(PyTuple_GET_ITEM(classes, i), i, &c->classes[i]) < 0)
            goto error;
    return capsule;
error:
    Py_DECREF(capsule);
    return NULL;
}

static PyMethodDef methods[] = {
    {"prepare", (PyCFunction)(void (*)(void))prepare, METH_FASTCALL,
     "prepare(entry, arrays, layout, classes, names) -> camera (see perception/geometric/glue.py)"},
    {"perceive", (PyCFunction)(void (*)(void))perceive, METH_FASTCALL,
     "perceive(frame, camera) -> Percepts, None or a robot count"},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {
    .m_base = PyModuleDef_HEAD_INIT,
    .m_name = "_percept_glue",
    .m_doc = "The geometric mode's frame in C (see perception/geometric/glue.py).",
    .m_size = -1,
    .m_methods = methods,
};

PyMODINIT_FUNC PyInit__percept_glue(void) { return PyModule_Create(&module); }
