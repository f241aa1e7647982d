//! The model-description schemas' enumerations (FMI 2.0.4 §2.2.7, FMI 3.0 §2.4.7), with their
//! standard spellings: one definition for the exporter that writes modelDescription.xml,
//! the importer that reads it and the tools that print it.

macro_rules! schema_enum {
    ($(#[$doc:meta])* $name:ident { $($variant:ident = $text:literal),* $(,)? }) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub enum $name { $(#[doc = concat!("`", $text, "` in modelDescription.xml.")] $variant),* }

        impl $name {
            /// Every value, in the standard's order.
            pub const ALL: &'static [$name] = &[$($name::$variant),*];

            /// The spelling in modelDescription.xml.
            pub fn as_str(self) -> &'static str {
                match self { $($name::$variant => $text),* }
            }

            /// The value of a spelling in modelDescription.xml.
            pub fn parse(text: &str) -> Option<Self> {
                match text { $($text => Some($name::$variant),)* _ => None }
            }
        }

        impl std::fmt::Display for $name {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.as_str())
            }
        }
    };
}

schema_enum! {
    /// `causality` of a ScalarVariable.
    Causality {
        Parameter = "parameter",
        CalculatedParameter = "calculatedParameter",
        Input = "input",
        Output = "output",
        Local = "local",
        Independent = "independent",
    }
}

schema_enum! {
    /// `causality` of an FMI 3.0 variable (`fmi3Variable.xsd`'s order): FMI 2.0's and the
    /// structural parameter.
    Causality3 {
        Parameter = "parameter",
        CalculatedParameter = "calculatedParameter",
        StructuralParameter = "structuralParameter",
        Input = "input",
        Output = "output",
        Local = "local",
        Independent = "independent",
    }
}

schema_enum! {
    /// The variable elements of FMI 3.0 (`fmi3Variable.xsd`).
    Element3 {
        Float32 = "Float32",
        Float64 = "Float64",
        Int8 = "Int8",
        UInt8 = "UInt8",
        Int16 = "Int16",
        UInt16 = "UInt16",
        Int32 = "Int32",
        UInt32 = "UInt32",
        Int64 = "Int64",
        UInt64 = "UInt64",
        Boolean = "Boolean",
        String = "String",
        Binary = "Binary",
        Enumeration = "Enumeration",
        Clock = "Clock",
    }
}

schema_enum! {
    /// `variability` of a ScalarVariable.
    Variability {
        Constant = "constant",
        Fixed = "fixed",
        Tunable = "tunable",
        Discrete = "discrete",
        Continuous = "continuous",
    }
}

schema_enum! {
    /// `initial` of a ScalarVariable.
    Initial {
        Exact = "exact",
        Approx = "approx",
        Calculated = "calculated",
    }
}

schema_enum! {
    /// The type element of a ScalarVariable (Enumeration is read as Integer).
    VarType {
        Real = "Real",
        Integer = "Integer",
        Boolean = "Boolean",
        String = "String",
    }
}

impl VarType {
    /// The type's name as the standard writes it ("Real", ...).
    pub fn name(self) -> &'static str {
        self.as_str()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_spelling_reads_back() {
        for c in Causality::ALL {
            assert_eq!(Causality::parse(c.as_str()), Some(*c));
        }
        for v in Variability::ALL {
            assert_eq!(Variability::parse(v.as_str()), Some(*v));
        }
        for i in Initial::ALL {
            assert_eq!(Initial::parse(i.as_str()), Some(*i));
        }
        assert_eq!(Causality::CalculatedParameter.to_string(), "calculatedParameter");
        assert_eq!(Causality::parse("calculatedparameter"), None);
    }
}
