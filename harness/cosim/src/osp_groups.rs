//! OSP variable groups: a `VariableGroupConnection` of an OspSystemStructure joins two
//! groups that each simulator's `<modelName>_OspModelDescription.xml` declares (beside the
//! FMU, else beside the system file, as libcosim looks for it). The groups' nested groups
//! are joined pair by pair in order, then their variables pair by pair in order; each pair
//! is a connection whose direction the variables' causalities give.

use crate::error::Result;
use crate::spec::Connection;
use crate::xml::{attr, bad, elements, line, parse_file, read_file};
use std::path::{Path, PathBuf};

/// A `VariableGroupConnection` as the system file writes it: (simulator, group) at each
/// end, and where it stands.
#[derive(Debug, Clone, PartialEq)]
pub struct GroupConnection {
    /// One end: (simulator, group name).
    pub a: (String, String),
    /// The other end.
    pub b: (String, String),
    /// The system file and line, for errors.
    pub at: String,
    /// The `VectorSum` function (its name and dimension) whose input group `a` is and
    /// whose output feeds group `b`: each pair of variables becomes a term of a sum.
    pub sum: Option<(String, usize)>,
}

/// A variable group of an OspModelDescription: its kind (`Force`, `Generic`, ...), its
/// variables in order and the groups nested in it.
#[derive(Debug, Clone, PartialEq)]
pub struct Group {
    /// The group's name.
    pub name: String,
    /// Its element's name: LinearMechanicalPort, Force, LinearVelocity, Generic, ...
    pub kind: String,
    /// The variables it lists (`<Variable ref="..."/>`), in order.
    pub variables: Vec<String>,
    /// The groups inside it, in order.
    pub groups: Vec<Group>,
}

impl Group {
    /// The group named `name`: this one, or the first found inside it, depth first.
    fn find(&self, name: &str) -> Option<&Group> {
        if self.name == name {
            return Some(self);
        }
        self.groups.iter().find_map(|g| g.find(name))
    }
}

/// The deepest nesting of groups read (ports hold two or three levels).
const MAX_DEPTH: usize = 64;

fn group_of(path: &Path, n: roxmltree::Node, depth: usize) -> Result<Group> {
    if depth > MAX_DEPTH {
        return Err(bad(
            path,
            format!("line {}: variable groups nested deeper than {MAX_DEPTH}", line(n)),
        ));
    }
    let mut g = Group {
        name: attr(path, n, "name")?.to_string(),
        kind: n.tag_name().name().to_string(),
        variables: Vec::new(),
        groups: Vec::new(),
    };
    for c in elements(n) {
        match c.tag_name().name() {
            "Variable" => g.variables.push(attr(path, c, "ref")?.to_string()),
            _ => g.groups.push(group_of(path, c, depth + 1)?),
        }
    }
    Ok(g)
}

/// The variable groups of an OspModelDescription file, at its top level.
pub fn read_groups(path: &Path) -> Result<Vec<Group>> {
    let text = read_file(path, "OSP model description")?;
    let doc = parse_file(path, &text)?;
    let root = doc.root_element();
    if root.tag_name().name() != "OspModelDescription" {
        return Err(bad(
            path,
            format!("the root element is <{}>, not OspModelDescription", root.tag_name().name()),
        ));
    }
    let Some(groups) = elements(root).find(|c| c.tag_name().name() == "VariableGroups") else {
        return Ok(Vec::new());
    };
    elements(groups).map(|g| group_of(path, g, 1)).collect()
}

/// Where libcosim looks for a simulator's OspModelDescription: `<model_name>_OspModelDescription.xml`
/// beside its FMU, else beside the system file.
pub fn description_path(model_name: &str, fmu: &Path, system_dir: &Path) -> PathBuf {
    let file = format!("{model_name}_OspModelDescription.xml");
    let beside = fmu.parent().unwrap_or(Path::new(".")).join(&file);
    if beside.is_file() {
        beside
    } else {
        system_dir.join(file)
    }
}

/// The connections a group connection stands for: the nested groups of `a` and `b` joined
/// in order, then their variables in order (each as `a → b`; the caller turns a pair
/// round where its causalities say so). An error names both groups and what differs.
pub fn expand(c: &GroupConnection, a: &Group, b: &Group, out: &mut Vec<Connection>) -> Result<()> {
    let differ = |what: &str, na: usize, nb: usize| {
        crate::error::Error::System(format!(
            "{}: the variable groups {}:{} and {}:{} do not match: {na} and {nb} {what}",
            c.at, c.a.0, a.name, c.b.0, b.name
        ))
    };
    if a.groups.len() != b.groups.len() {
        return Err(differ("nested groups", a.groups.len(), b.groups.len()));
    }
    for (ga, gb) in a.groups.iter().zip(&b.groups) {
        expand(c, ga, gb, out)?;
    }
    if a.variables.len() != b.variables.len() {
        return Err(differ("variables", a.variables.len(), b.variables.len()));
    }
    for (va, vb) in a.variables.iter().zip(&b.variables) {
        out.push(Connection {
            from: (c.a.0.clone(), va.clone()),
            to: (c.b.0.clone(), vb.clone()),
            factor: 1.0,
            offset: 0.0,
            sum: c.sum.as_ref().map(|s| s.0.clone()),
        });
    }
    Ok(())
}

/// The group named `name` among `groups` (nested ones included), or an error naming the
/// file and the groups it has.
pub fn find<'g>(groups: &'g [Group], name: &str, file: &Path, at: &str) -> Result<&'g Group> {
    groups.iter().find_map(|g| g.find(name)).ok_or_else(|| {
        let mut names = Vec::new();
        fn all<'a>(gs: &'a [Group], out: &mut Vec<&'a str>) {
            for g in gs {
                out.push(&g.name);
                all(&g.groups, out);
            }
        }
        all(groups, &mut names);
        crate::error::Error::System(format!(
            "{at}: {} declares no variable group \"{name}\" (it declares {})",
            file.display(),
            if names.is_empty() {
                "none".to_string()
            } else {
                format!("\"{}\"", names.join("\", \""))
            }
        ))
    })
}

/// The line of a node, for [`GroupConnection::at`].
pub(crate) fn at(path: &Path, n: roxmltree::Node) -> String {
    format!("{}, line {}", path.display(), line(n))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write(text: &str) -> (tempfile::TempDir, PathBuf) {
        let d = tempfile::tempdir().expect("a temporary folder");
        let p = d.path().join("Plant_OspModelDescription.xml");
        std::fs::write(&p, text).expect("write");
        (d, p)
    }

    const PORTS: &str = r#"<OspModelDescription xmlns="https://open-simulation-platform.com/OspModelDescription/1.0.0" version="1.0">
  <VariableGroups>
    <LinearMechanicalPort name="port">
      <Force name="force"><Variable ref="f.x"/><Variable ref="f.y"/></Force>
      <LinearVelocity name="velocity"><Variable ref="v.x"/><Variable ref="v.y"/></LinearVelocity>
    </LinearMechanicalPort>
    <Generic name="one"><Variable ref="u"/></Generic>
  </VariableGroups>
</OspModelDescription>"#;

    #[test]
    fn nested_groups_join_in_order_then_their_variables() {
        let (_d, p) = write(PORTS);
        let gs = read_groups(&p).expect("read");
        assert_eq!(gs.len(), 2);
        let port = find(&gs, "port", &p, "here").expect("found");
        assert_eq!((port.kind.as_str(), port.groups.len()), ("LinearMechanicalPort", 2));
        assert_eq!(find(&gs, "velocity", &p, "here").expect("nested").variables, ["v.x", "v.y"]);
        let c = GroupConnection {
            a: ("a".into(), "port".into()),
            b: ("b".into(), "port".into()),
            at: "here".into(),
            sum: None,
        };
        let mut out = Vec::new();
        expand(&c, port, port, &mut out).expect("same shape");
        let pairs: Vec<(String, String)> =
            out.iter().map(|c| (c.from.1.clone(), c.to.1.clone())).collect();
        let want = [("f.x", "f.x"), ("f.y", "f.y"), ("v.x", "v.x"), ("v.y", "v.y")];
        assert_eq!(pairs, want.map(|(x, y)| (x.to_string(), y.to_string())));
        assert!(out.iter().all(|c| c.from.0 == "a" && c.to.0 == "b"));
    }

    #[test]
    fn groups_of_another_shape_or_a_missing_name_are_refused_by_name() {
        let (_d, p) = write(PORTS);
        let gs = read_groups(&p).expect("read");
        let c = GroupConnection {
            a: ("a".into(), "port".into()),
            b: ("b".into(), "one".into()),
            at: "sys.xml, line 9".into(),
            sum: None,
        };
        let mut out = Vec::new();
        let (port, one) =
            (find(&gs, "port", &p, "x").expect("a"), find(&gs, "one", &p, "x").expect("b"));
        let e = expand(&c, port, one, &mut out).unwrap_err().to_string();
        assert!(
            e.contains("sys.xml, line 9")
                && e.contains("a:port and b:one")
                && e.contains("2 and 0 nested groups"),
            "{e}"
        );
        let e = find(&gs, "prot", &p, "sys.xml, line 9").unwrap_err().to_string();
        assert!(
            e.contains("no variable group \"prot\"") && e.contains("\"port\", \"force\""),
            "{e}"
        );
        let (_d, q) = write("<SystemStructure/>");
        assert!(read_groups(&q).unwrap_err().to_string().contains("not OspModelDescription"));
    }
}
