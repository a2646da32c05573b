//! A minimal scene graph (Skript 3.2.1, 7): nodes with a transform relative to their parent.
//! The model matrix of a node is the product of the transforms on the path from the root,
//! multiplied up exactly like the lecture's traversal (`modelMatrix.multiply(translation)`):
//! `world_from_node = parent_from_node(root) · … · parent_from_node(node)`.

use core::fmt::Debug;
use core::ops::Mul;

use glam::{DMat3, DMat4, Mat3, Mat4};

use crate::error::{MathError, Result};

/// A homogeneous transform matrix a scene graph can hold: `Mat4`/`DMat4` for 3D scenes,
/// `Mat3`/`DMat3` for 2D ones.
pub trait NodeTransform: Copy + Debug + PartialEq + Mul<Output = Self> {
    /// The identity.
    const IDENTITY: Self;
    /// All entries finite.
    fn is_finite(&self) -> bool;
}

macro_rules! impl_node_transform {
    ($($m:ty),*) => {$(
        impl NodeTransform for $m {
            const IDENTITY: Self = <$m>::IDENTITY;
            fn is_finite(&self) -> bool {
                <$m>::is_finite(self)
            }
        }
    )*};
}
impl_node_transform!(Mat3, Mat4, DMat3, DMat4);

/// Index of a node in a [`SceneGraph`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct NodeId(pub usize);

/// One node: a name, its parent and its transform relative to the parent.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneNode<M = Mat4> {
    /// A name, for display.
    pub name: String,
    /// The parent, `None` for a root.
    pub parent: Option<NodeId>,
    /// The node's transform in its parent's frame.
    pub parent_from_node: M,
}

/// A forest of transform nodes. Parents are always added before their children, so the graph
/// cannot contain cycles.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneGraph<M = Mat4> {
    nodes: Vec<SceneNode<M>>,
}

impl<M> Default for SceneGraph<M> {
    fn default() -> Self {
        Self { nodes: Vec::new() }
    }
}

impl<M: NodeTransform> SceneGraph<M> {
    /// An empty graph.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a root node.
    pub fn add_root(&mut self, name: impl Into<String>, world_from_node: M) -> NodeId {
        self.nodes.push(SceneNode {
            name: name.into(),
            parent: None,
            parent_from_node: world_from_node,
        });
        NodeId(self.nodes.len() - 1)
    }

    /// Adds a child of `parent`; fails when `parent` does not exist or the matrix is not finite.
    pub fn add_child(
        &mut self,
        parent: NodeId,
        name: impl Into<String>,
        parent_from_node: M,
    ) -> Result<NodeId> {
        self.node(parent)?;
        if !parent_from_node.is_finite() {
            return Err(MathError::NonFinite {
                what: "scene node transform",
            });
        }
        self.nodes.push(SceneNode {
            name: name.into(),
            parent: Some(parent),
            parent_from_node,
        });
        Ok(NodeId(self.nodes.len() - 1))
    }

    /// The node `id`.
    pub fn node(&self, id: NodeId) -> Result<&SceneNode<M>> {
        self.nodes.get(id.0).ok_or(MathError::InvalidParameter {
            name: "node id",
            value: id.0 as f64,
            reason: "no such node in the scene graph",
        })
    }

    /// Replaces the transform of node `id`.
    pub fn set_transform(&mut self, id: NodeId, parent_from_node: M) -> Result<()> {
        self.node(id)?;
        if !parent_from_node.is_finite() {
            return Err(MathError::NonFinite {
                what: "scene node transform",
            });
        }
        self.nodes[id.0].parent_from_node = parent_from_node;
        Ok(())
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// True when there are no nodes.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The nodes from the root down to `id`.
    pub fn path(&self, id: NodeId) -> Result<Vec<NodeId>> {
        let mut path = vec![id];
        let mut cur = self.node(id)?.parent;
        while let Some(p) = cur {
            path.push(p);
            cur = self.node(p)?.parent;
        }
        path.reverse();
        Ok(path)
    }

    /// The model matrix of `id`: the transforms along its path, root first.
    pub fn world_from_node(&self, id: NodeId) -> Result<M> {
        let mut m = M::IDENTITY;
        for n in self.path(id)? {
            m = m * self.nodes[n.0].parent_from_node;
        }
        Ok(m)
    }

    /// Visits every node depth-first from each root, with its model matrix, the way a renderer
    /// traverses the graph starting from the identity.
    pub fn traverse(&self, mut visit: impl FnMut(NodeId, &SceneNode<M>, M)) {
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); self.nodes.len()];
        let mut stack = Vec::new();
        for (i, n) in self.nodes.iter().enumerate() {
            match n.parent {
                Some(p) => children[p.0].push(i),
                None => stack.push((i, M::IDENTITY)),
            }
        }
        stack.reverse();
        while let Some((i, parent)) = stack.pop() {
            let m = parent * self.nodes[i].parent_from_node;
            visit(NodeId(i), &self.nodes[i], m);
            for &c in children[i].iter().rev() {
                stack.push((c, m));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::transform::{rotation_z, translation};
    use glam::Vec3;

    /// set_transform replaces one node's parent_from_node: its children follow, its parent
    /// does not; a missing node or a non-finite matrix is an error and changes nothing.
    #[test]
    fn set_transform_moves_the_subtree() {
        let mut g = SceneGraph::<Mat4>::new();
        let root = g.add_root("root", Mat4::from_translation(Vec3::X));
        let arm = g.add_child(root, "arm", Mat4::IDENTITY).unwrap();
        let hand = g
            .add_child(arm, "hand", Mat4::from_translation(Vec3::Y))
            .unwrap();
        g.set_transform(arm, Mat4::from_translation(Vec3::Z * 2.0))
            .unwrap();
        let p = |m: Mat4| m.transform_point3(Vec3::ZERO);
        assert_eq!(p(g.world_from_node(root).unwrap()), Vec3::X);
        assert_eq!(p(g.world_from_node(arm).unwrap()), Vec3::new(1.0, 0.0, 2.0));
        assert_eq!(
            p(g.world_from_node(hand).unwrap()),
            Vec3::new(1.0, 1.0, 2.0)
        );
        assert!(g.set_transform(NodeId(9), Mat4::IDENTITY).is_err());
        assert!(
            g.set_transform(arm, Mat4::from_translation(Vec3::NAN))
                .is_err()
        );
        assert_eq!(
            p(g.world_from_node(hand).unwrap()),
            Vec3::new(1.0, 1.0, 2.0)
        );
    }

    #[test]
    fn model_matrix_is_path_product() {
        let mut g = SceneGraph::<Mat4>::new();
        let root = g.add_root("root", Mat4::IDENTITY);
        let t = g
            .add_child(root, "move", translation(Vec3::new(5.0, 3.0, 0.0)))
            .unwrap();
        let r = g
            .add_child(t, "turn", rotation_z(-core::f32::consts::FRAC_PI_4))
            .unwrap();
        let m = g.world_from_node(r).unwrap();
        let want =
            translation(Vec3::new(5.0, 3.0, 0.0)) * rotation_z(-core::f32::consts::FRAC_PI_4);
        assert!(m.abs_diff_eq(want, 1e-6));
        let mut seen = Vec::new();
        g.traverse(|id, _, w| seen.push((id, w)));
        assert_eq!(seen.len(), 3);
        assert!(seen[2].1.abs_diff_eq(want, 1e-6));
        assert!(g.add_child(NodeId(99), "x", Mat4::IDENTITY).is_err());
        assert!(g.world_from_node(NodeId(7)).is_err());
    }

    /// A forest of two roots: traversal is depth-first, roots and children in the order they
    /// were added, each with the product of its path; len, is_empty and path by hand.
    #[test]
    fn traversal_order_and_paths_in_a_forest() {
        let mut g = SceneGraph::<DMat3>::new();
        assert!(g.is_empty());
        assert_eq!(g.len(), 0);
        let t = |x: f64, y: f64| crate::transform::f64::translation_2d(glam::DVec2::new(x, y));
        let a = g.add_root("a", t(1.0, 0.0));
        let b = g.add_child(a, "b", t(0.0, 1.0)).unwrap();
        let c = g.add_child(a, "c", t(0.0, 2.0)).unwrap();
        let d = g.add_root("d", t(10.0, 0.0));
        let e = g.add_child(b, "e", t(0.0, 4.0)).unwrap();
        assert_eq!(
            (a, b, c, d, e),
            (NodeId(0), NodeId(1), NodeId(2), NodeId(3), NodeId(4))
        );
        assert!(!g.is_empty() && g.len() == 5);
        assert_eq!(g.path(e).unwrap(), vec![a, b, e]);
        assert_eq!(g.path(d).unwrap(), vec![d]);
        assert_eq!(g.node(e).unwrap().name, "e");
        assert_eq!(g.node(e).unwrap().parent, Some(b));
        let mut seen = Vec::new();
        g.traverse(|id, n, m| seen.push((id, n.name.clone(), m.z_axis.truncate())));
        let origin = |x: f64, y: f64| glam::DVec2::new(x, y);
        assert_eq!(
            seen,
            vec![
                (a, "a".to_string(), origin(1.0, 0.0)),
                (b, "b".to_string(), origin(1.0, 1.0)),
                (e, "e".to_string(), origin(1.0, 5.0)),
                (c, "c".to_string(), origin(1.0, 2.0)),
                (d, "d".to_string(), origin(10.0, 0.0)),
            ]
        );
        assert_eq!(
            g.world_from_node(e).unwrap().z_axis.truncate(),
            origin(1.0, 5.0)
        );
        // a non-finite child is refused and not added
        assert!(g.add_child(a, "nan", t(f64::NAN, 0.0)).is_err());
        assert_eq!(g.len(), 5);
    }
}
