# The lab's scene built for Cycles in Blender 3.4 (docs/blender.md). `shadelab export --blender
# FILE.py` writes SCENE (the object `scene --json` prints) and ENV_MAP above this text; run
#   blender -b --factory-startup -noaudio -P FILE.py -- --out FRAME.exr [--samples N] [--seed S] [--threads T]
# to render a linear float EXR the size of the lab's frame (RGBA, alpha 1 on the object, 0 off it),
# or open FILE.py in Blender's text editor and run it to get the scene without rendering.
import math
import os
import sys

import bpy
from mathutils import Matrix, Vector

# Lab (right-handed, +Y up, camera down -Z) to Blender (right-handed, +Z up): a quarter turn about +X.
TO_BLENDER = Matrix(((1, 0, 0), (0, 0, -1), (0, 1, 0)))
# Blender's equirect lookup puts the map's centre at +X and u = 1/4 at +Y; the lab's centre is -Z
# (Blender +Y) and u = 3/4 is +X: the lab's map is read at this turn (-90 degrees about Z) of a direction.
TO_BLENDER_MAP = Matrix(((0, 1, 0), (-1, 0, 0), (0, 0, 1)))


def b(v):
    return TO_BLENDER @ Vector(v)


def options():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    o = {"out": None, "samples": 64, "seed": 0, "threads": 1}
    i = 0
    while i < len(argv):
        key = argv[i].lstrip("-")
        if key not in o or i + 1 >= len(argv):
            raise SystemExit("blender_scene: unknown option or missing value: %s (known: --out, --samples, --seed, --threads)" % argv[i])
        o[key] = argv[i + 1] if key == "out" else int(argv[i + 1])
        i += 2
    return o


def link(tree, a, b_):
    tree.links.new(a, b_)


def frame_matrix(x, y, z, position):
    """The world matrix whose local axes are x, y, z (Blender frame) at position."""
    m = Matrix.Identity(4)
    for r in range(3):
        m[r][0], m[r][1], m[r][2], m[r][3] = x[r], y[r], z[r], position[r]
    return m


def add_object(name, data):
    obj = bpy.data.objects.new(name, data)
    bpy.context.scene.collection.objects.link(obj)
    return obj


def emission_material(name, rgb, one_sided=False):
    """Radiance rgb (W/(m^2 sr)): Cycles's emission shader of strength 1 emits its colour as radiance."""
    m = bpy.data.materials.new(name)
    m.use_nodes = True
    t = m.node_tree
    t.nodes.clear()
    out = t.nodes.new("ShaderNodeOutputMaterial")
    em = t.nodes.new("ShaderNodeEmission")
    em.inputs["Color"].default_value = (*rgb, 1)
    em.inputs["Strength"].default_value = 1.0
    link(t, em.outputs[0], out.inputs["Surface"])
    return m


def surface_material(spec):
    """The lab's material (SCENE['material']): Lambert, GGX, their sum, a mirror, plus an ambient term."""
    m = bpy.data.materials.new("material")
    m.use_nodes = True
    t = m.node_tree
    t.nodes.clear()
    out = t.nodes.new("ShaderNodeOutputMaterial")
    shaders = []
    model = spec["model"]
    if model in ("lambert", "lambert + ggx"):
        albedo = spec["albedo"] if model == "lambert" else spec["diffuse"]["albedo"]
        d = t.nodes.new("ShaderNodeBsdfDiffuse")  # roughness 0: Lambert, albedo / pi
        d.inputs["Color"].default_value = (*albedo, 1)
        d.inputs["Roughness"].default_value = 0.0
        shaders.append(d.outputs[0])
    if model in ("ggx", "lambert + ggx"):
        s = spec["specular"]
        # Metallic 1: F = F0 + (1 - F0) FH(v.h), FH Cycles's normalised dielectric Fresnel (ior 1.5
        # from specular 0.5) in place of Schlick's (1 - v.h)^5; F0 = 1 gives F = 1 in both.
        p = t.nodes.new("ShaderNodeBsdfPrincipled")
        p.distribution = "MULTI_GGX" if s.get("multiscatter") else "GGX"
        p.inputs["Base Color"].default_value = (*s["f0"], 1)
        p.inputs["Metallic"].default_value = 1.0
        p.inputs["Specular"].default_value = 0.5
        p.inputs["Specular Tint"].default_value = 0.0
        p.inputs["Roughness"].default_value = s["roughness"]  # Cycles squares it: alpha = roughness^2, the lab's
        p.inputs["Sheen"].default_value = 0.0
        p.inputs["Clearcoat"].default_value = 0.0
        shaders.append(p.outputs[0])
    if model == "mirror":
        g = t.nodes.new("ShaderNodeBsdfGlossy")
        g.distribution = "SHARP"
        g.inputs["Color"].default_value = (*spec["reflectance"], 1)
        shaders.append(g.outputs[0])
    if "ambient_term" in spec:
        e = t.nodes.new("ShaderNodeEmission")
        e.inputs["Color"].default_value = (*spec["ambient_term"]["added"], 1)
        e.inputs["Strength"].default_value = 1.0
        shaders.append(e.outputs[0])
    if not shaders:
        raise SystemExit("blender_scene: material model '%s' has no Cycles counterpart" % model)
    total = shaders[0]
    for s in shaders[1:]:
        add = t.nodes.new("ShaderNodeAddShader")
        link(t, total, add.inputs[0])
        link(t, s, add.inputs[1])
        total = add.outputs[0]
    link(t, total, out.inputs["Surface"])
    return m


def exact_sphere(name, center, radius, material, camera_visible=True):
    """A point cloud of one point: Cycles intersects it as an exact sphere, normal (P - centre) / r."""
    ng = bpy.data.node_groups.new(name, "GeometryNodeTree")
    ng.outputs.new("NodeSocketGeometry", "Geometry")
    out = ng.nodes.new("NodeGroupOutput")
    pts = ng.nodes.new("GeometryNodePoints")
    pts.inputs["Count"].default_value = 1
    pts.inputs["Position"].default_value = b(center)
    pts.inputs["Radius"].default_value = radius
    sm = ng.nodes.new("GeometryNodeSetMaterial")
    sm.inputs["Material"].default_value = material
    link(ng, pts.outputs[0], sm.inputs["Geometry"])
    link(ng, sm.outputs[0], out.inputs[0])
    obj = add_object(name, bpy.data.meshes.new(name))
    obj.modifiers.new(name, "NODES").node_group = ng
    obj.visible_camera = camera_visible
    return obj


def square(name, center, half, material):
    """The lab's plane: a square of half_extent about center, normal +Y (lab), two-sided."""
    c, h = Vector(center), half
    corners = [b(c + Vector(d)) for d in ((-h, 0, -h), (-h, 0, h), (h, 0, h), (h, 0, -h))]
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata(corners, [], [(0, 1, 2, 3)])
    mesh.materials.append(material)
    return add_object(name, mesh)


def build_world(env, env_map):
    w = bpy.data.worlds.new("world")
    bpy.context.scene.world = w
    w.use_nodes = True
    t = w.node_tree
    t.nodes.clear()
    out = t.nodes.new("ShaderNodeOutputWorld")
    coord = t.nodes.new("ShaderNodeTexCoord")
    # The lookup direction: Blender world -> lab world -> the lab's map frame (map_from_world) -> Blender's map frame.
    m = TO_BLENDER_MAP @ TO_BLENDER @ Matrix(env["map_from_world"]) @ TO_BLENDER.transposed()
    xyz = t.nodes.new("ShaderNodeCombineXYZ")
    for r in range(3):
        dot = t.nodes.new("ShaderNodeVectorMath")
        dot.operation = "DOT_PRODUCT"
        dot.inputs[1].default_value = m[r]
        link(t, coord.outputs["Generated"], dot.inputs[0])
        link(t, dot.outputs["Value"], xyz.inputs[r])
    tex = t.nodes.new("ShaderNodeTexEnvironment")
    tex.projection = "EQUIRECTANGULAR"
    tex.interpolation = "Linear"
    img = bpy.data.images.load(env_map)
    img.colorspace_settings.name = "Non-Color"  # the texels as the lab holds them, no conversion
    tex.image = img
    link(t, xyz.outputs[0], tex.inputs["Vector"])
    bg = t.nodes.new("ShaderNodeBackground")
    bg.inputs["Strength"].default_value = 1.0  # the map written holds the lab's scaled, sanitised texels
    link(t, tex.outputs["Color"], bg.inputs["Color"])
    if env["shaded_by_technique"]:
        link(t, bg.outputs[0], out.inputs["Surface"])
    else:  # the map is only the background: camera rays see it, the object is not lit by it
        path = t.nodes.new("ShaderNodeLightPath")
        mix = t.nodes.new("ShaderNodeMixShader")
        black = t.nodes.new("ShaderNodeBackground")
        black.inputs["Strength"].default_value = 0.0
        link(t, path.outputs["Is Camera Ray"], mix.inputs[0])
        link(t, black.outputs[0], mix.inputs[1])
        link(t, bg.outputs[0], mix.inputs[2])
        link(t, mix.outputs[0], out.inputs["Surface"])
    w.cycles.sampling_method = "MANUAL"
    w.cycles.sample_map_resolution = min(img.size[0], 4096)


def area_light(name, kind, x, y, size_x, size_y, position, area, emission, drawn):
    """A Cycles area light emits along its local -Z with radiance P / (4 A) (eval_fac = 0.25 invarea)."""
    data = bpy.data.lights.new(name, "AREA")
    data.shape = kind
    data.size, data.size_y = size_x, size_y
    peak = max(emission)
    data.color = [c / peak for c in emission] if peak > 0 else (1, 1, 1)
    data.energy = 4.0 * area * peak
    obj = add_object(name, data)
    obj.matrix_world = frame_matrix(x, y, x.cross(y), position)
    obj.visible_camera = drawn
    return obj


def build_lights(lights, drawn):
    for i, L in enumerate(lights):
        if not L["shaded_by_technique"]:
            continue  # the technique does not shade it; its reference leaves it out too
        name, kind = "light%d_%s" % (i, L["kind"]), L["kind"]
        if kind == "rect":
            hu, hv = b(L["half_u"]), b(L["half_v"])
            u, v = hu.normalized(), hv.normalized()
            area = 4 * hu.length * hv.length
            # v x u = -(u x v): local -Z along the lit side's normal u x v.
            area_light(name, "RECTANGLE", v, u, 2 * hv.length, 2 * hu.length, b(L["position"]), area, L["radiance"], drawn)
            if L.get("two_sided"):
                area_light(name + "_back", "RECTANGLE", u, v, 2 * hu.length, 2 * hv.length, b(L["position"]), area, L["radiance"], drawn)
        elif kind == "disc":
            n = b(L["normal"]).normalized()
            x = n.orthogonal().normalized()
            r = L["radius"]
            # local Z = -n: x, y = Z x x
            z = -n
            area_light(name, "DISK", x, z.cross(x), 2 * r, 2 * r, b(L["position"]), math.pi * r * r, L["radiance"], drawn)
        elif kind == "sphere":
            exact_sphere(name, L["position"], L["radius"], emission_material(name, L["radiance"]), drawn)
        elif kind == "point":
            data = bpy.data.lights.new(name, "POINT")
            data.shadow_soft_size = 0.0
            peak = max(L["intensity"])
            data.color = [c / peak for c in L["intensity"]] if peak > 0 else (1, 1, 1)
            data.energy = 4.0 * math.pi * peak  # Cycles: I = P / (4 pi) W/sr
            add_object(name, data).location = b(L["position"])
        elif kind == "directional":
            data = bpy.data.lights.new(name, "SUN")
            data.angle = 0.0
            peak = max(L["irradiance"])
            data.color = [c / peak for c in L["irradiance"]] if peak > 0 else (1, 1, 1)
            data.energy = peak  # a sun's strength is its irradiance, W/m^2
            z = b(L["direction"]).normalized()  # towards the light: the sun shines along its -Z
            x = z.orthogonal().normalized()
            add_object(name, data).matrix_world = frame_matrix(x, z.cross(x), z, Vector((0, 0, 0)))
        else:
            raise SystemExit("blender_scene: light kind '%s' has no Cycles counterpart" % kind)


def build_camera(cam):
    data = bpy.data.cameras.new("camera")
    data.type = "PERSP"
    data.sensor_fit = "VERTICAL"
    data.sensor_height = 24.0
    data.lens = 12.0 / math.tan(math.radians(cam["fov_y_deg"]) / 2)  # vertical fov_y over the sensor's height
    data.clip_start, data.clip_end = 1e-4, 1e6
    obj = add_object("camera", data)
    # Blender's camera looks down its local -Z with +Y up.
    obj.matrix_world = frame_matrix(b(cam["right"]), b(cam["up"]), -b(cam["forward"]), b(cam["position"]))
    bpy.context.scene.camera = obj


def build(scene, env_map, o):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    sc = bpy.context.scene
    build_camera(scene["camera"])
    build_world(scene["environment"], env_map)
    mat = surface_material(scene["material"])
    ob = scene["object"]
    if ob["kind"] == "sphere":
        exact_sphere("object", ob["center"], ob["radius"], mat)
    elif ob["kind"] == "plane":
        square("object", ob["center"], ob["half_extent"], mat)
    else:
        raise SystemExit("blender_scene: object '%s' has no exact Cycles counterpart" % ob["kind"])
    build_lights(scene["lights"], scene["lights_drawn"])

    sc.render.engine = "CYCLES"
    cy = sc.cycles
    cy.device = "CPU"
    cy.samples = o["samples"]
    cy.seed = o["seed"]
    cy.use_adaptive_sampling = False
    cy.use_denoising = False
    cy.max_bounces = 0  # direct light only: the lab's references integrate the lights and the map seen from each point
    cy.sample_clamp_direct = cy.sample_clamp_indirect = 0.0
    cy.light_sampling_threshold = 0.0  # no light is skipped as too dim
    cy.blur_glossy = 0.0
    # Rays through each pixel's centre: a Gaussian 0.01 pixels wide (Cycles's box filter is always one pixel wide).
    cy.pixel_filter_type = "GAUSSIAN"
    cy.filter_width = 0.01
    r = sc.render
    r.resolution_x, r.resolution_y = scene["camera"]["width"], scene["camera"]["height"]
    r.resolution_percentage = 100
    r.pixel_aspect_x = r.pixel_aspect_y = 1
    r.film_transparent = True  # alpha 1 exactly where the centre ray hits: compare --image checks it against the lab's mask
    r.threads_mode = "FIXED"
    r.threads = o["threads"]
    sc.view_settings.view_transform = "Standard"
    sc.view_settings.look = "None"
    sc.view_settings.exposure = 0.0
    sc.view_settings.gamma = 1.0
    im = r.image_settings
    im.file_format = "OPEN_EXR"
    im.color_mode = "RGBA"
    im.color_depth = "32"
    im.exr_codec = "ZIP"
    r.use_file_extension = False


def main():
    o = options()
    env_map = os.path.join(os.path.dirname(os.path.abspath(__file__)), ENV_MAP)
    build(SCENE, env_map, o)
    if o["out"]:
        bpy.context.scene.render.filepath = os.path.abspath(o["out"])
        bpy.ops.render.render(write_still=True)


main()
