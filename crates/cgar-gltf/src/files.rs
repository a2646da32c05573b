//! Files held in memory by name: what a browser's multi-file picker or a drop of several files
//! gives, where no folder exists to resolve a model's references against.

/// A model file and the files it refers to, in memory (a `.gltf` with its `.bin` and images,
/// an OBJ with its MTL and textures). A reference is found by its last path segment,
/// percent-decoded (`textures/wood%20dark.png` finds `wood dark.png`): a picker gives bare
/// file names.
///
/// ```
/// use cgar_gltf::FileSet;
/// let mut files = FileSet::new();
/// files.insert("scene.gltf", b"{}".to_vec());
/// files.insert("scene data.bin", vec![0; 8]);
/// assert_eq!(files.get("buffers/scene%20data.bin").map(<[u8]>::len), Some(8));
/// assert!(files.get("other.bin").is_none());
/// ```
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct FileSet {
    files: Vec<(String, Vec<u8>)>,
}

impl FileSet {
    /// No files.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a file; a second file of the same name replaces the first.
    pub fn insert(&mut self, name: impl Into<String>, bytes: Vec<u8>) {
        let name = name.into();
        match self.files.iter_mut().find(|(n, _)| *n == name) {
            Some((_, b)) => *b = bytes,
            None => self.files.push((name, bytes)),
        }
    }

    /// The file a reference names: its last path segment, percent-decoded, against the names
    /// (their own last segment, so a name given with a folder still matches).
    pub fn get(&self, reference: &str) -> Option<&[u8]> {
        let wanted = last_segment(reference);
        let wanted = urlencoding::decode(wanted).unwrap_or_else(|_| wanted.into());
        self.files
            .iter()
            .find(|(n, _)| last_segment(n) == wanted)
            .map(|(_, b)| b.as_slice())
    }

    /// The names, in the order they were added.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.files.iter().map(|(n, _)| n.as_str())
    }

    /// The number of files.
    pub fn len(&self) -> usize {
        self.files.len()
    }

    /// Whether there is no file.
    pub fn is_empty(&self) -> bool {
        self.files.is_empty()
    }
}

impl<S: Into<String>> FromIterator<(S, Vec<u8>)> for FileSet {
    fn from_iter<I: IntoIterator<Item = (S, Vec<u8>)>>(iter: I) -> Self {
        let mut set = Self::new();
        for (name, bytes) in iter {
            set.insert(name, bytes);
        }
        set
    }
}

fn last_segment(path: &str) -> &str {
    path.rsplit(['/', '\\']).next().unwrap_or(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_reference_finds_its_file_by_the_last_segment_decoded() {
        let set: FileSet = [
            ("a/b/Model.bin", vec![1]),
            ("tex ture.png", vec![2]),
            ("Model.bin", vec![3]),
        ]
        .into_iter()
        .collect();
        // the first added with that segment wins; a folder in the name does not matter
        assert_eq!(set.get("Model.bin"), Some(&[1u8][..]));
        assert_eq!(set.get("x\\Model.bin"), Some(&[1u8][..]));
        assert_eq!(set.get("images/tex%20ture.png"), Some(&[2u8][..]));
        // names are case-sensitive, as URIs are
        assert_eq!(set.get("model.bin"), None);
        assert_eq!(set.len(), 3);
        assert!(!set.is_empty());
        assert_eq!(
            set.names().collect::<Vec<_>>(),
            ["a/b/Model.bin", "tex ture.png", "Model.bin"]
        );
    }

    #[test]
    fn the_same_name_twice_keeps_the_second_bytes() {
        let mut set = FileSet::new();
        assert!(set.is_empty());
        set.insert("a.bin", vec![1]);
        set.insert("a.bin", vec![2, 2]);
        assert_eq!((set.len(), set.get("a.bin")), (1, Some(&[2u8, 2][..])));
        // a malformed percent escape is taken literally
        set.insert("100%.bin", vec![9]);
        assert_eq!(set.get("100%.bin"), Some(&[9u8][..]));
    }
}
