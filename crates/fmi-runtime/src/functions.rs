//! What a standard's table of C functions ([`fmi2_functions!`](crate::fmi2_functions),
//! [`fmi3_functions!`](crate::fmi3_functions)) is turned into. Each table
//! is a macro that hands its rows to one of the generators here:
//!
//! * [`__fmi_calls!`](crate::__fmi_calls), in the front's module: the
//!   `Call` enum (one variant per row), its names, masks and the variable
//!   types each reaches ([`crate::instance::Call`]), the front's
//!   [`Front::call`](crate::instance::Front::call) (the `for` column), and
//!   `FUNCTIONS`, the names of all functions in header order, which the
//!   build's export check and the reliability tests' importer use;
//! * [`__fmi_exports!`](crate::__fmi_exports), in an FMU's `cdylib`
//!   (through `export_fmi2!`/`export_fmi3!`): one `#[no_mangle]` function
//!   per row, calling its implementation;
//! * [`__fmi_imports!`](crate::__fmi_imports), in the front's `import`
//!   module: `Functions`, the typed pointers of one loaded library, for
//!   importers (the reliability tests).
//!
//! A row reads
//!
//! ```text
//! Call = cName(argument: [C type], ...) -> return type,
//!     mask STATES, for [operations it serves], reaches [variable types],
//!     how implementation ["reason"];
//! ```
//!
//! where `how` is `own` (the front's `ffi::implementation::<Model>` with
//! the C arguments), `shared` (`front::implementation::<Model, Front>` with
//! the row's `Call` first, then the C arguments) or `refused` (an error
//! naming the reason, the feature these FMUs do not have; the
//! implementation names the field of `Functions`). The C types are the
//! short names of the front's `types::short`.

/// The `Call` enum, its names, masks and reaches, the operation mapping and
/// `FUNCTIONS`, from a table's rows (see the [module](crate::functions)).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi_calls {
    ( ($Front:ident)
      $( $Call:ident = $cname:ident ( $($arg:ident : [$($ty:tt)+]),* ) -> $ret:tt,
         mask $mask:expr, for [$($op:ident)*], reaches [$($acc:ident)*],
         $how:ident $imp:ident $($what:literal)? ; )*
    ) => {
        /// The C functions of this standard, one per row of its table.
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub enum Call {
            $( #[doc = concat!("`", stringify!($cname), "`.")] $Call, )*
        }

        impl Call {
            /// Every function, in header order.
            pub const ALL: &'static [Call] = &[$(Call::$Call),*];
        }

        /// The names of all C functions of this standard, in header order:
        /// what every shared library of this standard exports.
        pub const FUNCTIONS: &[&str] = &[$(stringify!($cname)),*];

        impl $crate::instance::Call for Call {
            fn name(self) -> &'static str {
                match self {
                    $(Call::$Call => stringify!($cname),)*
                }
            }

            fn mask(self) -> u8 {
                match self {
                    $(Call::$Call => $mask,)*
                }
            }

            fn reaches(self) -> u8 {
                match self {
                    $(Call::$Call => 0 $(| $crate::instance::Access::$acc.bit())*,)*
                }
            }
        }

        /// The function of this standard that serves `op` (the table's `for`
        /// column): a compile error if a table leaves an operation out.
        const fn call_of(op: $crate::instance::Op) -> Call {
            match op {
                $($($crate::instance::Op::$op => Call::$Call,)*)*
            }
        }
    };
}

/// The exported C functions of a model, from a table's rows (see the
/// [module](crate::functions)).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi_exports {
    ( ($std:ident $Front:ident $model:ty)
      $( $Call:ident = $cname:ident ( $($arg:ident : [$($ty:tt)+]),* ) -> $ret:tt,
         mask $mask:expr, for [$($op:ident)*], reaches [$($acc:ident)*],
         $how:ident $imp:ident $($what:literal)? ; )*
    ) => {
        $(
            #[doc = concat!("`", stringify!($cname), "`.\n\n# Safety\n\nCalled by an FMI importer with arguments as the standard specifies.")]
            #[unsafe(no_mangle)]
            #[allow(non_snake_case, clippy::unused_unit, clippy::too_many_arguments, unused_variables, unused_unsafe)]
            pub unsafe extern "C" fn $cname(
                $( $arg : $crate::__fmi_type!($std; $($ty)+) ),*
            ) -> $crate::__fmi_type!($std; $ret) {
                $crate::__fmi_body!($how $imp ($std $Front $model) $Call [$($what)?] ($($arg),*))
            }
        )*
    };
}

/// The body of one exported function (see [`__fmi_exports!`](crate::__fmi_exports)).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi_body {
    (own $imp:ident ($std:ident $Front:ident $model:ty) $Call:ident [] ($($arg:ident),*)) => {
        // SAFETY: the importer's arguments, as the standard specifies (the
        // implementation's contract).
        unsafe { $crate::$std::ffi::$imp::<$model>($($arg),*) }
    };
    (shared $imp:ident ($std:ident $Front:ident $model:ty) $Call:ident [] ($($arg:ident),*)) => {
        // SAFETY: as for `own`.
        unsafe {
            $crate::front::$imp::<$model, $crate::$std::$Front>($crate::$std::Call::$Call, $($arg),*)
        }
    };
    (refused $imp:ident ($std:ident $Front:ident $model:ty) $Call:ident [$what:literal] ($c:ident $(, $arg:ident)*)) => {
        // SAFETY: `$c` is the importer's instance pointer (the only argument read).
        unsafe { $crate::front::refuse::<$model, $crate::$std::$Front>($c, $crate::$std::Call::$Call, $what) }
    };
}

/// The typed function pointers of a loaded library, from a table's rows
/// (see the [module](crate::functions)).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi_imports {
    ( ($std:ident)
      $( $Call:ident = $cname:ident ( $($arg:ident : [$($ty:tt)+]),* ) -> $ret:tt,
         mask $mask:expr, for [$($op:ident)*], reaches [$($acc:ident)*],
         $how:ident $imp:ident $($what:literal)? ; )*
    ) => {
        /// Every C function of one loaded shared library of this standard,
        /// as an importer calls them: the types of the table, but statuses
        /// received as plain `c_int`s, so that an out-of-range value is an
        /// error of the importer's, not undefined behaviour.
        #[derive(Clone, Copy, Debug)]
        pub struct Functions {
            $(
                #[doc = concat!("`", stringify!($cname), "`.")]
                pub $imp: unsafe extern "C" fn($($crate::__fmi_import_type!($std; $($ty)+)),*)
                    -> $crate::__fmi_import_type!($std; $ret),
            )*
        }

        impl Functions {
            /// Every function, found by `lookup` (the address of the
            /// exported symbol of that name, null if there is none); the
            /// first name it cannot find is the error.
            ///
            /// # Safety
            ///
            /// A non-null address `lookup` gives must be that of the C
            /// function of that name with the signature of the standard's
            /// header, and stay valid while the `Functions` are used.
            pub unsafe fn resolve(
                mut lookup: impl FnMut(&str) -> *const ::std::ffi::c_void,
            ) -> Result<Self, &'static str> {
                Ok(Self {
                    $(
                        $imp: {
                            let p = lookup(stringify!($cname));
                            if p.is_null() {
                                return Err(stringify!($cname));
                            }
                            // SAFETY: the caller's contract: `p` is this
                            // function, whose pointer has the size of a data
                            // pointer on every platform FMI supports.
                            unsafe {
                                ::std::mem::transmute::<
                                    *const ::std::ffi::c_void,
                                    unsafe extern "C" fn($($crate::__fmi_import_type!($std; $($ty)+)),*)
                                        -> $crate::__fmi_import_type!($std; $ret),
                                >(p)
                            }
                        },
                    )*
                })
            }
        }
    };
}

/// A short C type name of a table as the front declares it.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi_type {
    ($std:ident; ()) => { () };
    ($std:ident; usize) => { usize };
    ($std:ident; *const $($t:tt)+) => { *const $crate::__fmi_type!($std; $($t)+) };
    ($std:ident; *mut $($t:tt)+) => { *mut $crate::__fmi_type!($std; $($t)+) };
    ($std:ident; $t:ident) => { $crate::$std::types::short::$t };
}

/// A short C type name of a table as an importer receives it: statuses as
/// `c_int`s, also in the log callback it hands in.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi_import_type {
    ($std:ident; Status) => { ::std::ffi::c_int };
    ($std:ident; LogMessage) => { $crate::$std::types::short::ImportedLogMessage };
    ($std:ident; *const $($t:tt)+) => { *const $crate::__fmi_import_type!($std; $($t)+) };
    ($std:ident; *mut $($t:tt)+) => { *mut $crate::__fmi_import_type!($std; $($t)+) };
    ($std:ident; $($t:tt)+) => { $crate::__fmi_type!($std; $($t)+) };
}
