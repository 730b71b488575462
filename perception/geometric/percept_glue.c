/* perception._percept_glue: the geometric mode's frame, from SensorFrame to Percepts, in C.
 *
 * Why C: a geometric frame is a compiled kernel of about 13 us wrapped in Python that reads
 * some thirty numbers off the SensorFrame and makes a handful of percept objects. Measured
 * between image frames (caches cold, as in a match), the Python around the kernel took 23 us of
 * the frame's 44, numba's dispatch 4 us more. Here the same steps run without bytecode: the
 * numbers are read with the C API, the kernel is called through the address of its C entry
 * point (perception.kernel_entry), and the percepts are made by writing their slots, without
 * running their __init__ bytecode. perception.geometric keeps the same steps in Python as
 * the reference, and uses them when this module was not built; tests check that both give
 * equal percepts.
 *
 * prepare(address, numbers, tables, state, memory, out, context) checks a camera's arrays and
 * percept classes once and returns them as a capsule; perceive(frame, capsule) returns the
 * frame's Percepts; None when the kernel refuses the camera (the caller raises the camera's
 * error); or, when `numbers` has no room for the frame's robots, the number of robots to make
 * room for (prepare again with larger arrays). `context` is (landmarks, first_robot,
 * crossing_kinds, ball, landmark, robot, crossing, line_points, percepts): the landmark
 * (name, kind) of each object row (row 0, the ball, has None), the first robot row, the kind
 * of each crossing row, then each percept class as a (class, field names) pair, the names in
 * the order perceive gives the values. Each field must be a plain slot (a member descriptor).
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <structmember.h>

/* perception.fast_view.FrameNumbers: pose x, y, theta, camera height, pan, tilt, ball x, y,
 * then x, y, penalized of each robot */
#define FIRST_ROBOT_NUMBER 8
#define ROBOT_NUMBERS 3
#define OBJECT_COLUMNS 5   /* row, distance, bearing, cut, foot in image */
#define CROSSING_COLUMNS 3 /* x, y, kind row */
#define PERCEPT_CLASSES 6  /* ball, landmark, robot, crossing, line points, percepts */

/* perception.kernel_entry: frame, its length, tables, their length, random state, the errors'
 * memory, its length, out, its length, and the three counts written back */
typedef void (*kernel_fn)(double *, long long, double *, long long, unsigned long long *,
                          double *, long long, double *, long long, long long *);

static PyObject *s_pose, *s_head, *s_ball, *s_robots, *s_x, *s_y, *s_theta, *s_camera_height,
    *s_pan, *s_tilt, *s_penalized, *s_id, *s_team, *s_time;

/* One number of the frame into *dst; a TypeError names the field when it is no number. */
static int read_number(PyObject *value, double *dst, const char *field, Py_ssize_t robot) {
    double d = PyFloat_AsDouble(value);
    if (d == -1.0 && PyErr_Occurred()) {
        PyErr_Clear();
        if (robot < 0)
            PyErr_Format(PyExc_TypeError, "frame.%s: %R is no number", field, value);
        else
            PyErr_Format(PyExc_TypeError, "frame.robots[%zd].%s: %R is no number", robot, field,
                         value);
        return -1;
    }
    *dst = d;
    return 0;
}

static int read_attr(PyObject *obj, PyObject *name, double *dst, const char *field,
                     Py_ssize_t robot) {
    PyObject *value = PyObject_GetAttr(obj, name);
    if (value == NULL)
        return -1;
    int status = read_number(value, dst, field, robot);
    Py_DECREF(value);
    return status;
}

/* FrameNumbers of `frame` into buf: their count; minus it when buf has room for fewer; -1
 * with an exception set. */
static Py_ssize_t frame_numbers(PyObject *frame, double *buf, Py_ssize_t room) {
    PyObject *pose = NULL, *head = NULL, *ball = NULL, *ball_xy = NULL, *robots = NULL, *seq = NULL;
    Py_ssize_t count = -1;
    if ((pose = PyObject_GetAttr(frame, s_pose)) == NULL ||
        (head = PyObject_GetAttr(frame, s_head)) == NULL ||
        (ball = PyObject_GetAttr(frame, s_ball)) == NULL ||
        (robots = PyObject_GetAttr(frame, s_robots)) == NULL ||
        (seq = PySequence_Fast(robots, "frame.robots: not a sequence")) == NULL)
        goto done;
    Py_ssize_t n_robots = PySequence_Fast_GET_SIZE(seq);
    Py_ssize_t needed = FIRST_ROBOT_NUMBER + ROBOT_NUMBERS * n_robots;
    if (needed > room) {
        count = -needed;
        goto done;
    }
    if (read_attr(pose, s_x, buf, "pose.x", -1) || read_attr(pose, s_y, buf + 1, "pose.y", -1) ||
        read_attr(pose, s_theta, buf + 2, "pose.theta", -1) ||
        read_attr(head, s_camera_height, buf + 3, "head.camera_height", -1) ||
        read_attr(head, s_pan, buf + 4, "head.pan", -1) ||
        read_attr(head, s_tilt, buf + 5, "head.tilt", -1))
        goto done;
    if ((ball_xy = PySequence_Fast(ball, "frame.ball: no (x, y) sequence")) == NULL)
        goto done;
    if (PySequence_Fast_GET_SIZE(ball_xy) != 2) {
        PyErr_Format(PyExc_TypeError, "frame.ball: %R is no (x, y) pair", ball);
        goto done;
    }
    if (read_number(PySequence_Fast_GET_ITEM(ball_xy, 0), buf + 6, "ball[0]", -1) ||
        read_number(PySequence_Fast_GET_ITEM(ball_xy, 1), buf + 7, "ball[1]", -1))
        goto done;
    PyObject **items = PySequence_Fast_ITEMS(seq);
    for (Py_ssize_t j = 0; j < n_robots; j++) {
        double *at = buf + FIRST_ROBOT_NUMBER + ROBOT_NUMBERS * j;
        PyObject *robot_pose = PyObject_GetAttr(items[j], s_pose);
        if (robot_pose == NULL)
            goto done;
        int bad = read_attr(robot_pose, s_x, at, "pose.x", j) ||
                  read_attr(robot_pose, s_y, at + 1, "pose.y", j);
        Py_DECREF(robot_pose);
        if (bad || read_attr(items[j], s_penalized, at + 2, "penalized", j))
            goto done;
    }
    count = needed;
done:
    Py_XDECREF(pose);
    Py_XDECREF(head);
    Py_XDECREF(ball);
    Py_XDECREF(ball_xy);
    Py_XDECREF(robots);
    Py_XDECREF(seq);
    return count;
}

#define MAX_FIELDS 7

/* A percept class and where its fields' slots lie in an instance */
typedef struct {
    PyTypeObject *type;
    Py_ssize_t n_fields;
    Py_ssize_t offsets[MAX_FIELDS];
} Class;

/* An instance of a slotted class with its fields set to `values`, without its __init__ */
static PyObject *make(const Class *cls, PyObject *const *values) {
    PyObject *obj = cls->type->tp_alloc(cls->type, 0); /* slots start out NULL */
    if (obj == NULL)
        return NULL;
    for (Py_ssize_t i = 0; i < cls->n_fields; i++)
        *(PyObject **)((char *)obj + cls->offsets[i]) = Py_NewRef(values[i]);
    return obj;
}

/* make(), then the new object appended to `list` */
static int append_new(PyObject *list, const Class *cls, PyObject *const *values) {
    PyObject *obj = make(cls, values);
    if (obj == NULL)
        return -1;
    int status = PyList_Append(list, obj);
    Py_DECREF(obj);
    return status;
}

enum { BALL, LANDMARK, ROBOT, CROSSING, LINE_POINTS, PERCEPTS };
static const Py_ssize_t FIELDS[PERCEPT_CLASSES] = {4, 5, 3, 3, 2, 7};

/* A numpy array (held) and its data */
typedef struct {
    PyObject *array;
    void *data;
    Py_ssize_t length; /* in 8-byte items */
} Array;

/* What prepare() checked once: the kernel, its arrays, and how to make the percepts */
typedef struct {
    kernel_fn kernel;
    Array numbers, tables, state, memory, out;
    PyObject *landmarks, *crossing_kinds; /* tuples, held */
    Py_ssize_t first_robot;
    Class classes[PERCEPT_CLASSES]; /* types held */
} Camera;

static const char *CAMERA = "perception._percept_glue.Camera";

static void release_camera(PyObject *capsule) {
    Camera *camera = PyCapsule_GetPointer(capsule, CAMERA);
    if (camera == NULL)
        return;
    Py_XDECREF(camera->numbers.array);
    Py_XDECREF(camera->tables.array);
    Py_XDECREF(camera->state.array);
    Py_XDECREF(camera->memory.array);
    Py_XDECREF(camera->out.array);
    Py_XDECREF(camera->landmarks);
    Py_XDECREF(camera->crossing_kinds);
    for (int i = 0; i < PERCEPT_CLASSES; i++)
        Py_XDECREF(camera->classes[i].type);
    PyMem_Free(camera);
}

/* `array` held in *a if it is a C-contiguous array of 8-byte items (writable when asked) */
static int hold_array(PyObject *array, Array *a, int writable, const char *name) {
    Py_buffer view;
    if (PyObject_GetBuffer(array, &view, PyBUF_C_CONTIGUOUS | (writable ? PyBUF_WRITABLE : 0)) < 0)
        return -1;
    int ok = view.itemsize == 8 && view.len % 8 == 0;
    a->data = view.buf;
    a->length = view.len / 8;
    PyBuffer_Release(&view);
    if (!ok) {
        PyErr_Format(PyExc_TypeError, "%s: need an array of 8-byte numbers", name);
        return -1;
    }
    a->array = Py_NewRef(array);
    return 0;
}

/* Class i of the context: the type, and the slot offset of each named field */
static int hold_class(PyObject *pair, int i, Class *cls) {
    if (!PyTuple_Check(pair) || PyTuple_GET_SIZE(pair) != 2 ||
        !PyType_Check(PyTuple_GET_ITEM(pair, 0)) || !PyTuple_Check(PyTuple_GET_ITEM(pair, 1)) ||
        PyTuple_GET_SIZE(PyTuple_GET_ITEM(pair, 1)) != FIELDS[i]) {
        PyErr_Format(PyExc_TypeError, "context: percept class %d as (class, %zd field names)", i,
                     FIELDS[i]);
        return -1;
    }
    PyTypeObject *type = (PyTypeObject *)PyTuple_GET_ITEM(pair, 0);
    PyObject *names = PyTuple_GET_ITEM(pair, 1);
    cls->n_fields = FIELDS[i];
    for (Py_ssize_t j = 0; j < cls->n_fields; j++) {
        PyObject *name = PyTuple_GET_ITEM(names, j);
        PyObject *descr = PyDict_GetItemWithError(type->tp_dict, name); /* borrowed */
        /* a slot of this very class (another's may lie beyond its instances' end) */
        if (descr == NULL || !PyObject_TypeCheck(descr, &PyMemberDescr_Type) ||
            ((PyMemberDescrObject *)descr)->d_common.d_type != type ||
            ((PyMemberDescrObject *)descr)->d_member->type != T_OBJECT_EX) {
            if (!PyErr_Occurred())
                PyErr_Format(PyExc_TypeError, "%s.%S: not a slot", type->tp_name, name);
            return -1;
        }
        cls->offsets[j] = ((PyMemberDescrObject *)descr)->d_member->offset;
    }
    cls->type = (PyTypeObject *)Py_NewRef(type);
    return 0;
}

static PyObject *prepare(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    (void)self;
    if (nargs != 7) {
        PyErr_SetString(PyExc_TypeError,
                        "prepare(address, numbers, tables, state, memory, out, context)");
        return NULL;
    }
    Camera *camera = PyMem_Calloc(1, sizeof(Camera));
    if (camera == NULL)
        return PyErr_NoMemory();
    PyObject *capsule = PyCapsule_New(camera, CAMERA, release_camera);
    if (capsule == NULL) {
        PyMem_Free(camera);
        return NULL;
    }
    PyObject *context = args[6];
    camera->kernel = (kernel_fn)PyLong_AsVoidPtr(args[0]);
    if (camera->kernel == NULL) {
        if (!PyErr_Occurred())
            PyErr_SetString(PyExc_ValueError, "address: the kernel's entry point, not 0");
        goto fail;
    }
    if (hold_array(args[1], &camera->numbers, 1, "numbers") < 0 ||
        hold_array(args[2], &camera->tables, 0, "tables") < 0 ||
        hold_array(args[3], &camera->state, 1, "state") < 0 ||
        hold_array(args[4], &camera->memory, 1, "memory") < 0 ||
        hold_array(args[5], &camera->out, 1, "out") < 0)
        goto fail;
    if (camera->state.length != 4) {
        PyErr_SetString(PyExc_ValueError, "state: need four 64-bit words");
        goto fail;
    }
    if (!PyTuple_Check(context) || PyTuple_GET_SIZE(context) != 3 + PERCEPT_CLASSES) {
        PyErr_SetString(PyExc_TypeError, "context: not a tuple of 9");
        goto fail;
    }
    camera->first_robot = PyLong_AsSsize_t(PyTuple_GET_ITEM(context, 1));
    if (camera->first_robot == -1 && PyErr_Occurred())
        goto fail;
    PyObject *kinds = PyTuple_GET_ITEM(context, 2);
    /* a tuple of its own: the caller's list may change later */
    if ((camera->landmarks = PySequence_Tuple(PyTuple_GET_ITEM(context, 0))) == NULL)
        goto fail;
    if (camera->first_robot < 1 || PyTuple_GET_SIZE(camera->landmarks) != camera->first_robot ||
        !PyTuple_Check(kinds)) {
        PyErr_SetString(PyExc_TypeError,
                        "context: first_robot landmarks and a tuple of crossing kinds");
        goto fail;
    }
    for (Py_ssize_t row = 1; row < camera->first_robot; row++) {
        PyObject *mark = PyTuple_GET_ITEM(camera->landmarks, row);
        if (!PyTuple_Check(mark) || PyTuple_GET_SIZE(mark) != 2) {
            PyErr_Format(PyExc_TypeError, "context: landmark row %zd has no (name, kind)", row);
            goto fail;
        }
    }
    camera->crossing_kinds = Py_NewRef(kinds);
    for (int i = 0; i < PERCEPT_CLASSES; i++)
        if (hold_class(PyTuple_GET_ITEM(context, 3 + i), i, &camera->classes[i]) < 0)
            goto fail;
    return capsule;
fail:
    Py_DECREF(capsule);
    return NULL;
}

/* The team of robot j of the frame, a new reference */
static PyObject *team_of(PyObject *frame, Py_ssize_t j) {
    PyObject *robots = PyObject_GetAttr(frame, s_robots);
    if (robots == NULL)
        return NULL;
    PyObject *robot = PySequence_GetItem(robots, j);
    Py_DECREF(robots);
    if (robot == NULL)
        return NULL;
    PyObject *id = PyObject_GetAttr(robot, s_id);
    Py_DECREF(robot);
    if (id == NULL)
        return NULL;
    PyObject *team = PyObject_GetAttr(id, s_team);
    Py_DECREF(id);
    return team;
}

/* One object row (row, distance, bearing, cut, foot) as its percept */
static int add_object(PyObject *frame, const Camera *camera, const double *o, PyObject **ball,
                      PyObject *landmarks, PyObject *robots) {
    double row_value = o[0];
    if (!(row_value >= 0 && row_value < (double)PY_SSIZE_T_MAX)) {
        PyErr_SetString(PyExc_ValueError, "object row out of range");
        return -1;
    }
    Py_ssize_t row = (Py_ssize_t)row_value;
    PyObject *distance = PyFloat_FromDouble(o[1]), *bearing = PyFloat_FromDouble(o[2]);
    int status = -1;
    if (distance == NULL || bearing == NULL)
        goto done;
    if (row == 0) { /* BallPercept(d, b, None if cut else d, d) */
        PyObject *values[4] = {distance, bearing, o[3] != 0.0 ? Py_None : distance, distance};
        PyObject *made = make(&camera->classes[BALL], values);
        if (made != NULL) {
            Py_DECREF(*ball);
            *ball = made;
            status = 0;
        }
    } else if (row < camera->first_robot) { /* LandmarkPercept(name, kind, d, b, foot > 0) */
        PyObject *mark = PyTuple_GET_ITEM(camera->landmarks, row); /* checked by prepare() */
        PyObject *values[5] = {PyTuple_GET_ITEM(mark, 0), PyTuple_GET_ITEM(mark, 1), distance,
                               bearing, o[4] > 0 ? Py_True : Py_False};
        status = append_new(landmarks, &camera->classes[LANDMARK], values);
    } else { /* RobotPercept(team, d, b) */
        PyObject *team = team_of(frame, row - camera->first_robot);
        if (team != NULL) {
            PyObject *values[3] = {team, distance, bearing};
            status = append_new(robots, &camera->classes[ROBOT], values);
            Py_DECREF(team);
        }
    }
done:
    Py_XDECREF(distance);
    Py_XDECREF(bearing);
    return status;
}

static int add_crossing(const Camera *camera, const double *c, PyObject *crossings) {
    double kind_value = c[2];
    Py_ssize_t n_kinds = PyTuple_GET_SIZE(camera->crossing_kinds);
    if (!(kind_value >= 0 && kind_value < (double)n_kinds)) {
        PyErr_SetString(PyExc_ValueError, "crossing kind row out of range");
        return -1;
    }
    PyObject *x = PyFloat_FromDouble(c[0]), *y = PyFloat_FromDouble(c[1]);
    int status = -1;
    if (x != NULL && y != NULL) {
        PyObject *kind = PyTuple_GET_ITEM(camera->crossing_kinds, (Py_ssize_t)kind_value);
        PyObject *values[3] = {x, y, kind};
        status = append_new(crossings, &camera->classes[CROSSING], values);
    }
    Py_XDECREF(x);
    Py_XDECREF(y);
    return status;
}

/* A list of n floats from values */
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

/* The kernel's output (perception.geometric._percepts) as a Percepts */
static PyObject *build(PyObject *frame, const Camera *camera, const double *out,
                       const long long *counts) {
    PyObject *ball = Py_NewRef(Py_None), *landmarks = PyList_New(0), *robots = PyList_New(0),
             *crossings = PyList_New(0), *acoustic = PyList_New(0), *points = NULL, *xs = NULL,
             *ys = NULL, *time = NULL, *result = NULL;
    if (landmarks == NULL || robots == NULL || crossings == NULL || acoustic == NULL)
        goto done;
    const double *at = out;
    for (long long i = 0; i < counts[0]; i++, at += OBJECT_COLUMNS)
        if (add_object(frame, camera, at, &ball, landmarks, robots) < 0)
            goto done;
    for (long long i = 0; i < counts[1]; i++, at += CROSSING_COLUMNS)
        if (add_crossing(camera, at, crossings) < 0)
            goto done;
    Py_ssize_t n_points = (Py_ssize_t)counts[2];
    if (n_points) { /* LinePoints(xs, ys): the x of every point, then the y */
        xs = float_list(at, n_points);
        ys = xs == NULL ? NULL : float_list(at + n_points, n_points);
        if (ys == NULL)
            goto done;
        PyObject *values[2] = {xs, ys};
        points = make(&camera->classes[LINE_POINTS], values);
    } else {
        points = PyList_New(0);
    }
    if (points == NULL || (time = PyObject_GetAttr(frame, s_time)) == NULL)
        goto done;
    PyObject *values[7] = {time, ball, landmarks, points, crossings, robots, acoustic};
    result = make(&camera->classes[PERCEPTS], values);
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
    const Camera *camera = PyCapsule_GetPointer(args[1], CAMERA);
    if (camera == NULL)
        return NULL;
    double *numbers = camera->numbers.data;
    Py_ssize_t count = frame_numbers(frame, numbers, camera->numbers.length);
    if (count == -1)
        return NULL;
    if (count < 0) /* room for more robots first */
        return PyLong_FromSsize_t((-count - FIRST_ROBOT_NUMBER) / ROBOT_NUMBERS);
    long long counts[3];
    double *out = camera->out.data;
    camera->kernel(numbers, count, camera->tables.data, camera->tables.length,
                   camera->state.data, camera->memory.data, camera->memory.length, out,
                   camera->out.length, counts);
    if (counts[0] == -1)
        Py_RETURN_NONE;
    if (counts[0] < 0 || counts[1] < 0 || counts[2] < 0 ||
        counts[0] * OBJECT_COLUMNS + counts[1] * CROSSING_COLUMNS + counts[2] * 2 >
            camera->out.length) {
        PyErr_SetString(PyExc_RuntimeError, "the kernel's counts run past its output");
        return NULL;
    }
    return build(frame, camera, out, counts);
}

static PyMethodDef methods[] = {
    {"prepare", (PyCFunction)(void (*)(void))prepare, METH_FASTCALL,
     "prepare(address, numbers, tables, state, memory, out, context) -> camera"},
    {"perceive", (PyCFunction)(void (*)(void))perceive, METH_FASTCALL,
     "perceive(frame, camera) -> Percepts, None or a robot count: see the source"},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {
    .m_base = PyModuleDef_HEAD_INIT,
    .m_name = "_percept_glue",
    .m_doc = "The geometric mode's frame in C (see perception/percept_glue.c).",
    .m_size = -1,
    .m_methods = methods,
};

PyMODINIT_FUNC PyInit__percept_glue(void) {
    struct {
        PyObject **name;
        const char *text;
    } names[] = {
        {&s_pose, "pose"}, {&s_head, "head"}, {&s_ball, "ball"}, {&s_robots, "robots"},
        {&s_x, "x"}, {&s_y, "y"}, {&s_theta, "theta"}, {&s_camera_height, "camera_height"},
        {&s_pan, "pan"}, {&s_tilt, "tilt"}, {&s_penalized, "penalized"}, {&s_id, "id"},
        {&s_team, "team"}, {&s_time, "time"},
    };
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
        if ((*names[i].name = PyUnicode_InternFromString(names[i].text)) == NULL)
            return NULL;
    return PyModule_Create(&module);
}
