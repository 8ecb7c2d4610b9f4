//! The box: the paper's axis-aligned rectangular prism ([`PrismValues`]), h along y, w along
//! z, l along x, centred on (xc, yc, zc). Its closed forms are exact; its section is the same
//! rectangle all along its length.

use super::{ScriptFields, Section, Shape, ShapeInfo};
use crate::model::{PrismValues, Scalar};

/// The box's fields in the language, in the model's order.
pub const FIELDS: [&str; 6] = ["h", "w", "l", "xc", "yc", "zc"];

/// The box's row of the function table.
pub const INFO: ShapeInfo =
    ShapeInfo { name: "box", fields: &FIELDS, scad, cadquery, cadquery_helper: CADQUERY_HELPER, gmsh, mujoco };

const CADQUERY_HELPER: &str = concat!(
    "def box(l, h, w, xc, yc, zc):\n",
    "    \"\"\"A prism: l along x, h along y, w along z, centred on (xc, yc, zc).\"\"\"\n",
    "    return cq.Workplane(\"XY\").box(l, h, w).translate((xc, yc, zc))\n",
);

fn scad(([l, h, w], [xc, yc, zc]): &ScriptFields) -> String {
    format!("translate([{xc}, {yc}, {zc}]) cube([{l}, {h}, {w}], center = true);")
}

fn cadquery(([l, h, w], [xc, yc, zc]): &ScriptFields) -> String {
    format!("box({l}, {h}, {w}, {xc}, {yc}, {zc})")
}

fn gmsh(id: usize, [x, y, z]: [String; 3], [dx, dy, dz]: [String; 3]) -> String {
    format!("Box({id}) = {{{x}, {y}, {z}, {dx}, {dy}, {dz}}};")
}

fn mujoco(half: &str) -> String {
    format!(r#"type="box" size="{half}""#)
}

impl<T: Scalar> Shape<T> for PrismValues<T> {
    fn sign(&self) -> f64 {
        self.sign
    }
    fn is_foot(&self) -> bool {
        self.foot
    }
    fn mass(&self, rho: T) -> T {
        rho * self.h * self.w * self.l
    }
    fn centroid(&self) -> [T; 3] {
        [self.xc, self.yc, self.zc]
    }
    /// `(h² + w²)/12`, `(l² + w²)/12`, `(l² + h²)/12`.
    fn gyration(&self) -> [T; 3] {
        let twelve = T::constant(12.0);
        let (hh, ww, ll) = (self.h * self.h, self.w * self.w, self.l * self.l);
        [(hh + ww) / twelve, (ll + ww) / twelve, (ll + hh) / twelve]
    }
    fn x_extent(&self) -> (T, T) {
        let half = T::constant(0.5) * self.l;
        (self.xc - half, self.xc + half)
    }
    /// The rectangle `h × w`: `I_y = h w³/12`, `I_z = w h³/12`.
    fn section(&self, _x: f64) -> Section<T> {
        let (twelve, half) = (T::constant(12.0), T::constant(0.5));
        let (h, w) = (self.h, self.w);
        Section {
            area: h * w,
            centroid: [self.yc, self.zc],
            second_moment: [h * w * w * w / twelve, w * h * h * h / twelve],
            extent: [(self.yc - half * h, self.yc + half * h), (self.zc - half * w, self.zc + half * w)],
        }
    }
    fn bounds(&self) -> [(T, T); 3] {
        let half = T::constant(0.5);
        let b = |c: T, d: T| (c - half * d, c + half * d);
        [b(self.xc, self.l), b(self.yc, self.h), b(self.zc, self.w)]
    }
    fn size(&self) -> [T; 3] {
        [self.l, self.h, self.w]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shape::ShapeKind;

    fn unit_box() -> PrismValues<f64> {
        PrismValues { sign: 1.0, foot: false, h: 2.0, w: 3.0, l: 4.0, xc: 1.0, yc: 5.0, zc: -1.0 }
    }

    #[test]
    fn the_box_by_its_formulas() {
        let b = unit_box();
        assert_eq!(b.mass(10.0), 240.0);
        assert_eq!(b.centroid(), [1.0, 5.0, -1.0]);
        assert_eq!(b.gyration(), [13.0 / 12.0, 25.0 / 12.0, 20.0 / 12.0]);
        assert_eq!((b.x_extent(), b.x_faces()), ((-1.0, 3.0), vec![-1.0, 3.0]));
        assert_eq!(b.size(), [4.0, 2.0, 3.0]);
        let s = b.section(0.0);
        assert_eq!((s.area, s.centroid, s.second_moment), (6.0, [5.0, -1.0], [2.0 * 27.0 / 12.0, 3.0 * 8.0 / 12.0]));
        assert_eq!(s.extent, [(4.0, 6.0), (-2.5, 0.5)]);
        assert_eq!(b.bounds(), [(-1.0, 3.0), (4.0, 6.0), (-2.5, 0.5)]);
    }

    #[test]
    fn the_box_text_in_each_tool() {
        let info = ShapeKind::Box.info();
        let f = (["4".to_string(), "2".into(), "3".into()], ["1".to_string(), "5".into(), "-1".into()]);
        assert_eq!((info.scad)(&f), "translate([1, 5, -1]) cube([4, 2, 3], center = true);");
        assert_eq!((info.cadquery)(&f), "box(4, 2, 3, 1, 5, -1)");
        let s = |a: [&str; 3]| a.map(String::from);
        assert_eq!((info.gmsh)(7, s(["-1", "4", "-2.5"]), s(["4", "2", "3"])), "Box(7) = {-1, 4, -2.5, 4, 2, 3};");
        assert_eq!((info.mujoco)("0.02 0.005 0.01"), r#"type="box" size="0.02 0.005 0.01""#);
        assert_eq!(info.fields, ["h", "w", "l", "xc", "yc", "zc"]);
    }
}
